#include "sim/render/osmesa_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "sim/render/fisheye_rays.h"
#include "sim/render/ground_cover.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

constexpr int kGuard = 2;         // texels of guard ring around each cube face
constexpr float kNear = 0.01f;    // metres; the far plane is at infinity (reversed z)

[[noreturn]] void glFailure(const std::string& what) {
  throw std::runtime_error("osmesa renderer: " + what);
}

void checkGl(const char* stage) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    char code[16];
    std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(e));
    glFailure(std::string("OpenGL error ") + code + " in " + stage);
  }
}

const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 p_W;
layout(location = 1) in vec3 n_W;
layout(location = 2) in vec2 uv;
uniform mat4 clip_from_world;
out vec3 v_p;
out vec3 v_n;
out vec2 v_uv;
void main() {
  v_p = p_W;
  v_n = n_W;
  v_uv = uv;
  gl_Position = clip_from_world * vec4(p_W, 1.0);
}
)";

// Output 0: linear radiance and the surface id, class + 256 * (mesh + 1) (-1 where nothing was
// drawn); output 1: the range.
const char* kFragmentShader = R"(#version 450 core
in vec3 v_p;
in vec3 v_n;
in vec2 v_uv;
uniform vec3 eye_W;
uniform vec3 base_colour;
uniform vec3 emissive;
uniform bool has_texture;
uniform bool has_normals;
uniform bool sky_mesh;
uniform bool smooth_surface;
uniform bool lighting;
uniform float surface;
uniform sampler2D albedo_texture;
uniform vec3 sky_zenith;
uniform vec3 sky_horizon;
uniform vec3 ambient;
uniform bool has_sun;
uniform vec3 sun_direction;
uniform vec3 sun_irradiance;
uniform int lamp_count;
uniform float lamp_radius;
uniform sampler2D lamps;  // texel (0, i): position and range; (1, i): intensity
// The fisheye pixel that a face texel will be resampled into, for texture filtering: the
// camera's optical axis, the face's size and scale, and the fisheye pixel's angular size as a
// function of the angle off the axis (kAngleBins samples over [0, theta_max]).
uniform bool match_footprint;
uniform vec3 camera_axis_W;
uniform float face_size;
uniform float face_scale;
uniform float theta_max;
uniform float pixel_angle[64];
layout(location = 0) out vec4 radiance_label;
layout(location = 1) out float range;
const float kPi = 3.14159265;

// The reference's filter (texture.h): as many trilinear taps along the footprint's major axis
// as it is times longer than the minor one, rounded, up to four; each at the level of the larger
// of the minor axis and the major axis's share.
vec3 filtered(vec2 uv, vec2 duv_dx, vec2 duv_dy) {
  vec2 size = vec2(textureSize(albedo_texture, 0));
  vec2 ax = duv_dx * size, ay = duv_dy * size;
  float lx2 = dot(ax, ax), ly2 = dot(ay, ay);
  bool x_major = lx2 >= ly2;
  float major2 = x_major ? lx2 : ly2;
  float minor2 = x_major ? ly2 : lx2;
  if (major2 <= 1e-24) return textureLod(albedo_texture, uv, 0.0).rgb;
  int taps = 1 + int(major2 > 2.25 * minor2) + int(major2 > 6.25 * minor2) + int(major2 > 12.25 * minor2);
  float lod = 0.5 * log2(max(max(minor2, major2 / float(taps * taps)), 1e-16));
  vec2 major_uv = x_major ? duv_dx : duv_dy;
  if (dot(major_uv, major_uv) > 1.0) major_uv = normalize(major_uv);
  vec3 sum = vec3(0.0);
  for (int i = 0; i < taps; ++i) {
    float s = (float(i) + 0.5) / float(taps) - 0.5;
    sum += textureLod(albedo_texture, uv + s * major_uv, lod).rgb;
  }
  return sum / float(taps);
}

vec3 sky(vec3 d) {
  if (d.z < 0.0) return 0.6 * sky_horizon;
  return sky_horizon + sqrt(d.z) * (sky_zenith - sky_horizon);
}

void main() {
  vec3 d = v_p - eye_W;
  float t = length(d);
  d /= t;
  range = t;
  vec2 duv_dx = dFdx(v_uv), duv_dy = dFdy(v_uv);
  vec3 dp_dx = dFdx(v_p), dp_dy = dFdy(v_p);
  if (match_footprint) {
    // Scale the face texel's footprint to the fisheye pixel's: texel angle (2 / N) (1 + r^2)^-3/4
    // on a face of N texels inside the guard ring.
    vec2 XY = ((gl_FragCoord.xy / face_size) * 2.0 - 1.0) / face_scale;
    float texel = 2.0 / (face_size * face_scale) * pow(1.0 + dot(XY, XY), -0.75);
    float bin = clamp(acos(clamp(dot(d, camera_axis_W), -1.0, 1.0)) / theta_max, 0.0, 1.0) * 63.0;
    int b0 = min(int(bin), 62);
    float pixel = mix(pixel_angle[b0], pixel_angle[b0 + 1], bin - float(b0));
    float k = pixel / texel;
    duv_dx *= k;
    duv_dy *= k;
  }
  if (sky_mesh) {
    radiance_label = vec4(sky(d), surface);
    return;
  }
  vec3 albedo = base_colour;
  if (has_texture) albedo *= filtered(v_uv, duv_dx, duv_dy);
  vec3 L = emissive;
  if (!lighting) {
    L += albedo;
  } else {
    vec3 ng = normalize(cross(dp_dx, dp_dy));
    if (dot(ng, d) > 0.0) ng = -ng;
    vec3 n = ng;
    if (has_normals) {
      n = normalize(v_n);
      if (dot(n, ng) < 0.0) n = -n;
    }
    float up = 0.5 * (1.0 + n.z);
    vec3 E = ambient + kPi * (up * sky_zenith + (1.0 - up) * 0.5 * sky_horizon);
    if (has_sun) {
      float c = dot(n, sun_direction);
      if (c > 0.0 && dot(ng, sun_direction) > 0.0) E += c * sun_irradiance;
    }
    for (int i = 0; i < lamp_count; ++i) {
      vec4 pr = texelFetch(lamps, ivec2(0, i), 0);
      vec3 to = pr.xyz - v_p;
      float d2 = dot(to, to);
      float r = pr.w > 0.0 ? pr.w : lamp_radius;
      if (d2 >= r * r || d2 < 1e-8) continue;
      vec3 l = to * inversesqrt(d2);
      float c = dot(n, l);
      if (c <= 0.0 || dot(ng, l) <= 0.0) continue;
      E += (c / d2) * texelFetch(lamps, ivec2(1, i), 0).rgb;
    }
    if (smooth_surface) {  // the sky in the mirror (the ray tracer's, without its occlusion ray)
      float c = -dot(d, n);
      vec3 r = d + 2.0 * c * n;
      if (c > 0.0 && dot(r, ng) > 0.0) {
        float m = 1.0 - c;
        float F = 0.04 + 0.96 * (m * m * m * m * m);
        albedo *= 1.0 - F;
        L += F * sky(r);
      }
    }
    L += albedo / kPi * E;
  }
  radiance_label = vec4(L, surface);
}
)";

GLuint compileShader(GLenum type, const char* source) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glFailure(std::string("shader does not compile: ") + log);
  }
  return s;
}

GLint glWrap(WrapMode m) {
  switch (m) {
    case WrapMode::kRepeat: return GL_REPEAT;
    case WrapMode::kClampToEdge: return GL_CLAMP_TO_EDGE;
    case WrapMode::kMirroredRepeat: return GL_MIRRORED_REPEAT;
  }
  return GL_REPEAT;
}

// One face of the cube around a camera: its axes in the camera frame.
struct CubeFace {
  Eigen::Vector3d right, up, forward;
  Eigen::Matrix3f rows_f;  // right, up, forward as rows, in float for the per-pixel lookup
};

std::array<CubeFace, 6> cubeFaces() {
  std::array<CubeFace, 6> faces;
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    f[k / 2] = (k % 2 == 0) ? 1.0 : -1.0;
    const Eigen::Vector3d helper = (k / 2 == 1) ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d r = helper.cross(f).normalized();
    const Eigen::Vector3d u = f.cross(r);
    Eigen::Matrix3f rows;
    rows << r.transpose().cast<float>(), u.transpose().cast<float>(), f.transpose().cast<float>();
    faces[k] = {r, u, f, rows};
  }
  return faces;
}

// The face a camera-frame bearing points into: the axis of its largest component.
int faceOf(const Eigen::Vector3f& b) {
  const Eigen::Vector3f a = b.cwiseAbs();
  const int axis = (a.x() >= a.y() && a.x() >= a.z()) ? 0 : (a.y() >= a.z() ? 1 : 2);
  return 2 * axis + (b[axis] >= 0.0f ? 0 : 1);
}

Eigen::Matrix4f toGl(const Eigen::Matrix4d& m) { return m.cast<float>(); }

struct GlMesh {
  GLuint vao = 0, buffers[4] = {0, 0, 0, 0};
  GLsizei index_count = 0;
};

// The rendered faces of one camera, as read back: four floats (radiance, label) and the range
// per texel, bottom row first.
struct FaceImages {
  std::vector<float> radiance_label;
  std::vector<float> range;
};

// The part of a face that a camera's lookups touch (texels x..x+w-1, y..y+h-1, bottom row 0):
// the only part drawn (scissored) and read back. A side face of a 190 degree lens is used a
// little over half.
struct FaceRect {
  int x = 0, y = 0, w = 0, h = 0;
};

}  // namespace

struct OsMesaRenderer::Impl {
  const Scene& scene;
  const Rig& rig;
  RenderOptions options;
  std::mutex mutex;
  OSMesaContext context = nullptr;
  std::vector<uint8_t> default_buffer = std::vector<uint8_t>(4 * 4 * 4);
  GLuint program = 0, fbo = 0, colour = 0, range = 0, depth = 0, lamp_texture = 0;
  int fbo_size = 0;
  std::vector<GLuint> textures;
  std::vector<GlMesh> meshes;
  std::vector<CameraRays> rays;
  std::vector<int> face_size, face_inner;   // per camera: M (with guard) and N
  std::vector<std::array<bool, 6>> faces_used;
  std::vector<std::array<FaceRect, 6>> face_rect;
  std::array<CubeFace, 6> faces = cubeFaces();
  struct {
    GLint clip_from_world, eye_W, base_colour, emissive, has_texture, has_normals, sky_mesh, smooth_surface,
        lighting, surface, albedo_texture, sky_zenith, sky_horizon, ambient, has_sun, sun_direction,
        sun_irradiance, lamp_count, lamp_radius, lamps, match_footprint, camera_axis_W, face_size,
        face_scale, theta_max, pixel_angle;
  } u;
  static constexpr int kAngleBins = 64;
  std::vector<std::array<float, kAngleBins>> pixel_angle;  // per camera

  GroundCover cover;

  Impl(const Scene& s, const Rig& r, const RenderOptions& o)
      : scene(s), rig(r), options(o), cover(s, o.free_space_clearance) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!context) glFailure("OSMesa cannot create an OpenGL 4.5 core context (libosmesa6 with llvmpipe is needed)");
    makeCurrent();
    for (const RigCamera& c : rig.cameras) rays.emplace_back(*c.model);
    sizeFaces();
    buildProgram();
    uploadTextures();
    uploadMeshes();
    uploadLamps();
    buildFramebuffer();
    release();
  }

  ~Impl() {
    if (!context) return;
    makeCurrent();
    for (GlMesh& m : meshes) {
      glDeleteVertexArrays(1, &m.vao);
      glDeleteBuffers(4, m.buffers);
    }
    if (!textures.empty()) glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data());
    glDeleteTextures(1, &lamp_texture);
    glDeleteRenderbuffers(1, &colour);
    glDeleteRenderbuffers(1, &range);
    glDeleteRenderbuffers(1, &depth);
    glDeleteFramebuffers(1, &fbo);
    glDeleteProgram(program);
    release();
    OSMesaDestroyContext(context);
  }

  void makeCurrent() {
    if (!OSMesaMakeCurrent(context, default_buffer.data(), GL_UNSIGNED_BYTE, 4, 4))
      glFailure("OSMesaMakeCurrent failed");
  }
  void release() { OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0); }

  // Where camera c's bearing b (camera frame) is looked up: face k, texel coordinates (fx, fy)
  // with texel centres at integers, and the lower-left texel (x0, y0) of its bilinear cell.
  void faceCoordinates(size_t c, const Eigen::Vector3f& b, int* k, float* fx, float* fy, int* x0, int* y0) const {
    const int M = face_size[c];
    const float s = static_cast<float>(face_inner[c]) / M;
    *k = faceOf(b);
    const CubeFace& f = faces[*k];
    const Eigen::Vector3f XYZ = f.rows_f * b;
    *fx = (s * XYZ.x() / XYZ.z() + 1.0f) * 0.5f * M - 0.5f;
    *fy = (s * XYZ.y() / XYZ.z() + 1.0f) * 0.5f * M - 0.5f;
    *x0 = std::clamp(static_cast<int>(std::floor(*fx)), 0, M - 2);
    *y0 = std::clamp(static_cast<int>(std::floor(*fy)), 0, M - 2);
  }

  // cube_face_density texels per finest fisheye pixel at the face centre (so that no face texel
  // is larger than a fisheye pixel anywhere), and the faces that the lens's bearings reach.
  void sizeFaces() {
    for (size_t c = 0; c < rays.size(); ++c) {
      const CameraRays& r = rays[c];
      const float theta_max = static_cast<float>(rig.cameras[c].model->maxTheta());
      std::array<double, kAngleBins> sum{}, count{};
      float finest = std::numeric_limits<float>::infinity();
      std::array<bool, 6> used{};
      for (int y = 0; y < r.height(); ++y)
        for (int x = 0; x < r.width(); ++x) {
          if (!r.valid(x, y)) continue;
          finest = std::min({finest, r.dBearingDx(x, y).norm(), r.dBearingDy(x, y).norm()});
          used[faceOf(r.bearing(x, y))] = true;
          const int bin = std::clamp(static_cast<int>(std::lround(r.theta(x, y) / theta_max * (kAngleBins - 1))), 0, kAngleBins - 1);
          sum[bin] += std::sqrt(r.dBearingDx(x, y).cross(r.dBearingDy(x, y)).norm());
          count[bin] += 1.0;
        }
      // The pixel's angular size (square root of its solid angle) per bin; empty bins take
      // their neighbour's.
      std::array<float, kAngleBins> angle{};
      float last = 0.0f;
      for (int b = 0; b < kAngleBins; ++b) {
        if (count[b] > 0) last = static_cast<float>(sum[b] / count[b]);
        angle[b] = last;
      }
      for (int b = kAngleBins - 1; b >= 0; --b)
        if (count[b] > 0) last = angle[b]; else if (angle[b] == 0.0f) angle[b] = last;
      pixel_angle.push_back(angle);
      const int n = std::isfinite(finest) ? static_cast<int>(std::ceil(options.cube_face_density / finest)) : 16;
      face_inner.push_back(std::clamp(n, 16, 8192));
      face_size.push_back(face_inner.back() + 2 * kGuard);
      faces_used.push_back(used);
      // The texels the lookups reach, per face.
      std::array<int, 6> lo_x, lo_y, hi_x, hi_y;
      lo_x.fill(std::numeric_limits<int>::max());
      lo_y = lo_x;
      hi_x.fill(-1);
      hi_y = hi_x;
      for (int y = 0; y < r.height(); ++y)
        for (int x = 0; x < r.width(); ++x) {
          if (!r.valid(x, y)) continue;
          int k, x0, y0;
          float fx, fy;
          faceCoordinates(c, r.bearing(x, y), &k, &fx, &fy, &x0, &y0);
          lo_x[k] = std::min(lo_x[k], x0);
          lo_y[k] = std::min(lo_y[k], y0);
          hi_x[k] = std::max(hi_x[k], x0 + 1);
          hi_y[k] = std::max(hi_y[k], y0 + 1);
        }
      std::array<FaceRect, 6> rects;
      for (int k = 0; k < 6; ++k)
        if (used[k]) rects[k] = {lo_x[k], lo_y[k], hi_x[k] - lo_x[k] + 1, hi_y[k] - lo_y[k] + 1};
      face_rect.push_back(rects);
    }
  }

  void buildProgram() {
    const GLuint vs = compileShader(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = compileShader(GL_FRAGMENT_SHADER, kFragmentShader);
    program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096];
      glGetProgramInfoLog(program, sizeof log, nullptr, log);
      glFailure(std::string("shader program does not link: ") + log);
    }
    glDeleteShader(vs);
    glDeleteShader(fs);
    const auto loc = [&](const char* name) { return glGetUniformLocation(program, name); };
    u = {loc("clip_from_world"), loc("eye_W"), loc("base_colour"), loc("emissive"),
         loc("has_texture"), loc("has_normals"), loc("sky_mesh"), loc("smooth_surface"), loc("lighting"), loc("surface"),
         loc("albedo_texture"), loc("sky_zenith"), loc("sky_horizon"), loc("ambient"),
         loc("has_sun"), loc("sun_direction"), loc("sun_irradiance"), loc("lamp_count"),
         loc("lamp_radius"), loc("lamps"), loc("match_footprint"), loc("camera_axis_W"),
         loc("face_size"), loc("face_scale"), loc("theta_max"), loc("pixel_angle")};
    checkGl("shader set-up");
  }

  void uploadTextures() {
    textures.resize(scene.textures.size());
    if (!textures.empty()) glGenTextures(static_cast<GLsizei>(textures.size()), textures.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (size_t i = 0; i < scene.textures.size(); ++i) {
      const TextureImage& t = scene.textures[i];
      glBindTexture(GL_TEXTURE_2D, textures[i]);
      // Row 0 of the image (its top) goes to t = 0: glTF's texture coordinates need no flip.
      glTexImage2D(GL_TEXTURE_2D, 0, GL_SRGB8_ALPHA8, t.width, t.height, 0,
                   t.channels == 4 ? GL_RGBA : GL_RGB, GL_UNSIGNED_BYTE, t.pixels.data());
      glGenerateMipmap(GL_TEXTURE_2D);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    checkGl("texture upload");
  }

  void uploadMeshes() {
    meshes.resize(scene.meshes.size());
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
      const Mesh& mesh = scene.meshes[m];
      GlMesh& g = meshes[m];
      glGenVertexArrays(1, &g.vao);
      glBindVertexArray(g.vao);
      glGenBuffers(4, g.buffers);
      const auto attribute = [&](int slot, int components, const float* data, size_t count) {
        if (count == 0) {
          glDisableVertexAttribArray(slot);
          return;
        }
        glBindBuffer(GL_ARRAY_BUFFER, g.buffers[slot]);
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(count * components * sizeof(float)),
                     data, GL_STATIC_DRAW);
        glVertexAttribPointer(slot, components, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(slot);
      };
      attribute(0, 3, mesh.positions.empty() ? nullptr : mesh.positions[0].data(), mesh.positions.size());
      attribute(1, 3, mesh.normals.empty() ? nullptr : mesh.normals[0].data(), mesh.normals.size());
      attribute(2, 2, mesh.uvs.empty() ? nullptr : mesh.uvs[0].data(), mesh.uvs.size());
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.buffers[3]);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(uint32_t)),
                   mesh.indices.data(), GL_STATIC_DRAW);
      g.index_count = static_cast<GLsizei>(mesh.indices.size());
    }
    glBindVertexArray(0);
    checkGl("mesh upload");
  }

  void uploadLamps() {
    const int n = static_cast<int>(scene.lamps.size());
    std::vector<float> texels(static_cast<size_t>(std::max(n, 1)) * 8, 0.0f);
    for (int i = 0; i < n; ++i) {
      const PointLight& L = scene.lamps[i];
      float* t = &texels[static_cast<size_t>(i) * 8];
      t[0] = L.position.x(); t[1] = L.position.y(); t[2] = L.position.z(); t[3] = L.range;
      t[4] = L.intensity.x(); t[5] = L.intensity.y(); t[6] = L.intensity.z();
    }
    glGenTextures(1, &lamp_texture);
    glBindTexture(GL_TEXTURE_2D, lamp_texture);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 2, std::max(n, 1), 0, GL_RGBA, GL_FLOAT, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    checkGl("lamp upload");
  }

  void buildFramebuffer() {
    fbo_size = BevGrid::kPaperSize;
    for (int m : face_size) fbo_size = std::max(fbo_size, m);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    const auto renderbuffer = [&](GLuint* rb, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, rb);
      glBindRenderbuffer(GL_RENDERBUFFER, *rb);
      glRenderbufferStorage(GL_RENDERBUFFER, format, fbo_size, fbo_size);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, *rb);
    };
    renderbuffer(&colour, GL_RGBA32F, GL_COLOR_ATTACHMENT0);
    renderbuffer(&range, GL_R32F, GL_COLOR_ATTACHMENT1);
    renderbuffer(&depth, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
    const GLenum draw[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, draw);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      glFailure("the float framebuffer is not complete");
    // Reversed z into a float depth buffer: millimetre precision from the near plane to
    // kilometres, so that paint on the ground never fights the ground.
    using ClipControl = void (*)(GLenum, GLenum);
    const auto clip_control = reinterpret_cast<ClipControl>(OSMesaGetProcAddress("glClipControl"));
    if (!clip_control) glFailure("glClipControl is missing");
    clip_control(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_GREATER);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);
    glDisable(GL_MULTISAMPLE);
    checkGl("framebuffer set-up");
  }

  void setSceneUniforms(const Eigen::Vector3f& eye_W) {
    glUseProgram(program);
    glUniform3fv(u.eye_W, 1, eye_W.data());
    glUniform3fv(u.sky_zenith, 1, scene.sky_zenith.data());
    glUniform3fv(u.sky_horizon, 1, scene.sky_horizon.data());
    glUniform3fv(u.ambient, 1, scene.ambient.data());
    glUniform1i(u.lighting, options.lighting ? 1 : 0);
    glUniform1i(u.has_sun, scene.suns.empty() ? 0 : 1);
    if (!scene.suns.empty()) {
      glUniform3fv(u.sun_direction, 1, scene.suns[0].direction_to_light.data());
      glUniform3fv(u.sun_irradiance, 1, scene.suns[0].irradiance.data());
    }
    glUniform1i(u.lamp_count, static_cast<GLint>(scene.lamps.size()));
    glUniform1f(u.lamp_radius, options.lamp_radius);
    glUniform1i(u.albedo_texture, 0);
    glUniform1i(u.lamps, 1);
    glActiveTexture(GL_TEXTURE1);
    glBindTexture(GL_TEXTURE_2D, lamp_texture);
    glActiveTexture(GL_TEXTURE0);
  }

  // Draws the scene into the framebuffer's (size x size) corner; `bev` leaves out what does not
  // stand on the ground (ceilings, sky), as the reference's free-space rays do.
  void drawScene(const Eigen::Matrix4f& clip_from_world, int size, const FaceRect& scissor, bool bev) {
    glViewport(0, 0, size, size);
    glEnable(GL_SCISSOR_TEST);
    glScissor(scissor.x, scissor.y, scissor.w, scissor.h);
    const float clear_colour[] = {0.0f, 0.0f, 0.0f, -1.0f}, clear_range[] = {0.0f, 0.0f, 0.0f, 0.0f};
    glClearBufferfv(GL_COLOR, 0, clear_colour);
    glClearBufferfv(GL_COLOR, 1, clear_range);
    glClearDepth(0.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUniformMatrix4fv(u.clip_from_world, 1, GL_FALSE, clip_from_world.data());
    // From above, an obstacle standing on the ground shares its bottom's height with the ground:
    // the free classes are drawn first and the others win ties, so that the obstacle counts.
    for (int pass = 0; pass < (bev ? 2 : 1); ++pass)
    for (size_t m = 0; m < scene.meshes.size(); ++m) {
      const Mesh& mesh = scene.meshes[m];
      if (bev && !isOnGround(mesh.semantic_class)) continue;
      if (bev && isFreeSpace(mesh.semantic_class) != (pass == 0)) continue;
      glDepthFunc(bev && pass == 1 ? GL_GEQUAL : GL_GREATER);
      const Material* mat = mesh.material >= 0 ? &scene.materials[mesh.material] : nullptr;
      const Eigen::Vector3f base = mat ? mat->base_colour : Eigen::Vector3f::Ones();
      const Eigen::Vector3f emission = mat ? mat->emissive : Eigen::Vector3f::Zero();
      const bool textured = mat && mat->base_colour_texture >= 0 && !mesh.uvs.empty();
      glUniform3fv(u.base_colour, 1, base.data());
      glUniform3fv(u.emissive, 1, emission.data());
      glUniform1i(u.has_texture, textured ? 1 : 0);
      glUniform1i(u.has_normals, mesh.normals.empty() ? 0 : 1);
      glUniform1i(u.sky_mesh, mesh.semantic_class == SemanticClass::kSky ? 1 : 0);
      glUniform1i(u.smooth_surface, mat && mat->roughness < kSmoothRoughness ? 1 : 0);
      glUniform1f(u.surface, static_cast<float>(static_cast<int>(mesh.semantic_class) + 256 * (m + 1)));
      if (textured) {
        glBindTexture(GL_TEXTURE_2D, textures[mat->base_colour_texture]);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(mat->wrap_s));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(mat->wrap_t));
      }
      glBindVertexArray(meshes[m].vao);
      if (mesh.uvs.empty()) glVertexAttrib2f(2, 0.0f, 0.0f);
      if (mesh.normals.empty()) glVertexAttrib3f(1, 0.0f, 0.0f, 1.0f);
      glDrawElements(GL_TRIANGLES, meshes[m].index_count, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    checkGl("draw");
  }

  void readBack(const FaceRect& rect, bool with_range, FaceImages* out) {
    const size_t n = static_cast<size_t>(rect.w) * rect.h;
    out->radiance_label.resize(n * 4);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(rect.x, rect.y, rect.w, rect.h, GL_RGBA, GL_FLOAT, out->radiance_label.data());
    if (with_range) {
      out->range.resize(n);
      glReadBuffer(GL_COLOR_ATTACHMENT1);
      glReadPixels(rect.x, rect.y, rect.w, rect.h, GL_RED, GL_FLOAT, out->range.data());
    }
    checkGl("read back");
  }

  Eigen::Vector3f skyRadiance(const Eigen::Vector3f& d) const {
    if (d.z() < 0.0f) return 0.6f * scene.sky_horizon;
    return scene.sky_horizon + std::sqrt(d.z()) * (scene.sky_zenith - scene.sky_horizon);
  }

  CameraImages renderCamera(size_t c, const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                            const CameraConditions& conditions) {
    const RigCamera& cam = rig.cameras[c];
    const CameraRays& r = rays[c];
    const int M = face_size[c], N = face_inner[c];
    const double s = static_cast<double>(N) / M;
    const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C * conditions.T_Ccal_C;
    const Eigen::Matrix4d T_C_W = T_W_C.inverse().matrix();
    const Eigen::Matrix3f R_W_C = T_W_C.linear().cast<float>();
    const Eigen::Vector3f eye_W = T_W_C.translation().cast<float>();
    setSceneUniforms(eye_W);
    glUniform1i(u.match_footprint, 1);
    const Eigen::Vector3f axis_W = R_W_C.col(2);
    glUniform3fv(u.camera_axis_W, 1, axis_W.data());
    glUniform1f(u.face_size, static_cast<float>(M));
    glUniform1f(u.face_scale, static_cast<float>(s));
    glUniform1f(u.theta_max, static_cast<float>(cam.model->maxTheta()));
    glUniform1fv(u.pixel_angle, kAngleBins, pixel_angle[c].data());

    std::array<FaceImages, 6> images;
    for (int k = 0; k < 6; ++k) {
      if (!faces_used[c][k]) continue;
      const CubeFace& f = faces[k];
      // clip = (s X, s Y, near, Z) for the face coordinates (X, Y, Z) = (right, up, forward):
      // Z is the depth along the face's axis, near / Z the reversed depth.
      Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
      P.block<1, 3>(0, 0) = s * f.right.transpose();
      P.block<1, 3>(1, 0) = s * f.up.transpose();
      P(2, 3) = kNear;
      P.block<1, 3>(3, 0) = f.forward.transpose();
      const FaceRect& rect = face_rect[c][k];
      drawScene(toGl(P * T_C_W), M, rect, false);
      readBack(rect, true, &images[k]);  // the range places the labels' ground points
      // What no surface covers shows the sky, looked up along the texel's bearing.
      std::vector<float>& px = images[k].radiance_label;
      tbb::parallel_for(rect.y, rect.y + rect.h, [&](int row) {
        for (int col = rect.x; col < rect.x + rect.w; ++col) {
          float* t = &px[(static_cast<size_t>(row - rect.y) * rect.w + (col - rect.x)) * 4];
          if (t[3] >= 0.0f) continue;
          const double X = ((col + 0.5) / M * 2.0 - 1.0) / s, Y = ((row + 0.5) / M * 2.0 - 1.0) / s;
          const Eigen::Vector3f d_C = (X * f.right + Y * f.up + f.forward).normalized().cast<float>();
          const Eigen::Vector3f L = skyRadiance(R_W_C * d_C);
          t[0] = L.x();
          t[1] = L.y();
          t[2] = L.z();
        }
      });
    }

    CameraImages out;
    out.camera = cam.name;
    const int W = r.width(), H = r.height();
    out.rgb = cv::Mat(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
    out.label = cv::Mat(H, W, CV_8UC1, cv::Scalar(0));
    if (options.depth) out.range_mm = cv::Mat(H, W, CV_16UC1, cv::Scalar(0));
    const float theta_max = static_cast<float>(cam.model->maxTheta());
    const uint64_t noise_prefix = SensorModel::noisePrefix(options.seed, frame_index, c);
    SensorModel sensor = options.sensor;
    sensor.exposure *= conditions.exposure_gain;
    tbb::parallel_for(0, H, [&](int y) {
      for (int x = 0; x < W; ++x) {
        if (!r.valid(x, y)) continue;
        int k, x0, y0;
        float fx, fy;
        faceCoordinates(c, r.bearing(x, y), &k, &fx, &fy, &x0, &y0);
        const FaceRect& rect = face_rect[c][k];
        const std::vector<float>& px = images[k].radiance_label;
        const float ax = std::clamp(fx - x0, 0.0f, 1.0f), ay = std::clamp(fy - y0, 0.0f, 1.0f);
        const auto index = [&](int xx, int yy) { return static_cast<size_t>(yy - rect.y) * rect.w + (xx - rect.x); };
        const auto texel = [&](int xx, int yy) { return Eigen::Map<const Eigen::Vector3f>(&px[index(xx, yy) * 4]); };
        const size_t nearest = index(x0 + (ax >= 0.5f ? 1 : 0), y0 + (ay >= 0.5f ? 1 : 0));
        const float surface = px[nearest * 4 + 3];
        const Eigen::Vector3f L = (1 - ay) * ((1 - ax) * texel(x0, y0) + ax * texel(x0 + 1, y0)) +
                                  ay * ((1 - ax) * texel(x0, y0 + 1) + ax * texel(x0 + 1, y0 + 1));
        sensor.exposePixel(L, r.theta(x, y), theta_max, noise_prefix,
                                   static_cast<uint64_t>(y) * W + x, out.rgb.ptr<uint8_t>(y) + 3 * x);
        const float label = surface < 0.0f ? -1.0f : std::fmod(surface, 256.0f);
        SemanticClass cls = label < 0.0f ? SemanticClass::kSky : static_cast<SemanticClass>(std::lround(label));
        if (isFreeSpace(cls)) {  // the ground under an object is the object's (ground_cover.h)
          const Eigen::Vector3f p_W = eye_W + images[k].range[nearest] * (R_W_C * r.bearing(x, y));
          if (const std::optional<SemanticClass> above = cover.above(p_W)) cls = *above;
        }
        out.label.at<uint8_t>(y, x) = static_cast<uint8_t>(cls);
        if (options.depth && label >= 0.0f)
          out.range_mm.at<uint16_t>(y, x) = static_cast<uint16_t>(
              std::min(65535.0f, std::round(1000.0f * images[k].range[nearest])));
      }
    });
    return out;
  }

  cv::Mat freeSpace(const Eigen::Isometry3d& T_W_B) {
    const VehicleParams& v = rig.vehicle;
    const BevGrid grid(v.footprintCentre());
    const int N = grid.size();
    const double m = grid.metresPerPixel(), top = options.free_space_clearance;
    const Eigen::Vector2d c = grid.centre_B();
    // Cell (u, v) lands on window pixel (u, v): x_ndc = -2 (y_B - c_y) / (m N), y_ndc likewise
    // from x_B; depth (z_B + 1) / (top + 1), so that the highest surface below `top` wins.
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    P(0, 1) = -2.0 / (m * N);
    P(0, 3) = 2.0 * c.y() / (m * N);
    P(1, 0) = -2.0 / (m * N);
    P(1, 3) = 2.0 * c.x() / (m * N);
    P(2, 2) = 1.0 / (top + 1.0);
    P(2, 3) = 1.0 / (top + 1.0);
    P(3, 3) = 1.0;
    setSceneUniforms(T_W_B.translation().cast<float>());
    glUniform1i(u.match_footprint, 0);
    const FaceRect all{0, 0, N, N};
    drawScene(toGl(P * T_W_B.inverse().matrix()), N, all, true);
    FaceImages img;
    readBack(all, false, &img);
    cv::Mat out(N, N, CV_8UC1, cv::Scalar(kBevOccupied));
    for (int row = 0; row < N; ++row)
      for (int col = 0; col < N; ++col) {
        const Eigen::Vector2d p_B = grid.pixelToBase(Eigen::Vector2d(col, row));
        if (p_B.x() >= -v.rear_overhang && p_B.x() <= v.length - v.rear_overhang &&
            std::abs(p_B.y()) <= 0.5 * v.width) {
          out.at<uint8_t>(row, col) = kBevEgo;
          continue;
        }
        const float surface = img.radiance_label[(static_cast<size_t>(row) * N + col) * 4 + 3];
        if (surface >= 0.0f && isFreeSpace(static_cast<SemanticClass>(std::lround(std::fmod(surface, 256.0f)))))
          out.at<uint8_t>(row, col) = kBevFree;
      }
    return out;
  }
};

OsMesaRenderer::OsMesaRenderer(const Scene& scene, const Rig& rig, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(scene, rig, options)) {}

OsMesaRenderer::~OsMesaRenderer() = default;

int OsMesaRenderer::faceSize(size_t camera) const { return impl_->face_size.at(camera); }

RenderedFrame OsMesaRenderer::render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                                     const std::vector<CameraConditions>& cameras) const {
  VILIVO_CHECK(cameras.empty() || cameras.size() == impl_->rig.cameras.size());
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->makeCurrent();
  RenderedFrame f;
  try {
    for (size_t c = 0; c < impl_->rig.cameras.size(); ++c)
      f.cameras.push_back(impl_->renderCamera(c, T_W_B, frame_index, cameras.empty() ? CameraConditions() : cameras[c]));
    if (impl_->options.free_space) f.free_space = impl_->freeSpace(T_W_B);
  } catch (...) {
    impl_->release();
    throw;
  }
  impl_->release();
  return f;
}

}  // namespace vilivo::sim
