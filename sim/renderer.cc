#include "sim/renderer.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include "sim/embree_scene.h"
#include "sim/fisheye_rays.h"
#include "sim/texture.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

constexpr int kPacket = 16;         // rays per Embree packet: a 4 x 4 block of pixels
constexpr int kTile = 8;            // pixels per side of a work item: four packets
constexpr float kInvPi = 0.318309886f;
constexpr float kPi = 3.14159265f;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Denormals make traversal slow; Embree wants them flushed in every tracing thread.
struct FlushDenormals {
  FlushDenormals() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
};

// The lamps that light a point, found through a horizontal grid of cells a quarter of the
// largest range wide: each cell lists every lamp whose range reaches into it, as columns
// (position, squared range, intensity) padded to a multiple of four, tested four at a time in
// SSE. A garage pixel meets about a dozen candidates and is lit by about nine.
class LampGrid {
 public:
  // The strongest lamps at a point, strongest first, for shadow rays.
  struct Strongest {
    int count = 0;
    float strength[8];  // irradiance summed over R, G, B
    Eigen::Vector3f irradiance[8], direction[8];
    float distance[8];
  };

  LampGrid(const std::vector<PointLight>& lamps, float default_radius) : lamps_(lamps) {
    if (lamps.empty()) return;
    std::vector<float> radius(lamps.size());
    float max_r = 0.0f;
    lo_ = Eigen::Vector2f::Constant(kInf);
    Eigen::Vector2f hi = Eigen::Vector2f::Constant(-kInf);
    for (size_t i = 0; i < lamps.size(); ++i) {
      radius[i] = lamps[i].range > 0.0f ? lamps[i].range : default_radius;
      max_r = std::max(max_r, radius[i]);
      lo_ = lo_.cwiseMin(lamps[i].position.head<2>() - Eigen::Vector2f::Constant(radius[i]));
      hi = hi.cwiseMax(lamps[i].position.head<2>() + Eigen::Vector2f::Constant(radius[i]));
    }
    cell_ = std::max(0.25f * max_r, 0.5f);
    nx_ = static_cast<int>((hi.x() - lo_.x()) / cell_) + 1;
    ny_ = static_cast<int>((hi.y() - lo_.y()) / cell_) + 1;
    cells_.resize(static_cast<size_t>(nx_) * ny_);
    for (int cy = 0; cy < ny_; ++cy)
      for (int cx = 0; cx < nx_; ++cx) {
        const Eigen::Vector2f c_lo = lo_ + cell_ * Eigen::Vector2f(cx, cy);
        const Eigen::Vector2f c_hi = c_lo + Eigen::Vector2f::Constant(cell_);
        Cell& cell = cells_[static_cast<size_t>(cy) * nx_ + cx];
        cell.first = x_.size();
        for (size_t i = 0; i < lamps.size(); ++i) {
          // The lamp's range meets the cell where the cell's nearest point to it is in range.
          const Eigen::Vector2f q = lamps[i].position.head<2>().cwiseMax(c_lo).cwiseMin(c_hi);
          if ((q - lamps[i].position.head<2>()).norm() > radius[i] * 1.001f + 1e-3f) continue;
          push(lamps[i], radius[i], static_cast<int>(i));
        }
        while ((x_.size() - cell.first) % 4) push(PointLight{}, -1.0f, -1);  // never in range
        cell.count = x_.size() - cell.first;
      }
  }

  // Adds to *total the irradiance of every lamp whose range covers p and whose light meets the
  // front of both the shading normal n and the geometric normal ng, and keeps the `keep`
  // strongest of them (at most 8) in *strongest.
  void light(const Eigen::Vector3f& p, const Eigen::Vector3f& n, const Eigen::Vector3f& ng, int keep,
             Eigen::Vector3f* total, Strongest* strongest) const {
    strongest->count = 0;
    if (cells_.empty()) return;
    const float fx = (p.x() - lo_.x()) / cell_, fy = (p.y() - lo_.y()) / cell_;
    if (!(fx >= 0.0f && fy >= 0.0f && fx < nx_ && fy < ny_)) return;  // beyond every range
    const Cell& cell = cells_[static_cast<size_t>(static_cast<int>(fy)) * nx_ + static_cast<int>(fx)];
    const __m128 px = _mm_set1_ps(p.x()), py = _mm_set1_ps(p.y()), pz = _mm_set1_ps(p.z());
    const __m128 nx = _mm_set1_ps(n.x()), ny = _mm_set1_ps(n.y()), nz = _mm_set1_ps(n.z());
    const __m128 gx = _mm_set1_ps(ng.x()), gy = _mm_set1_ps(ng.y()), gz = _mm_set1_ps(ng.z());
    const __m128 zero = _mm_setzero_ps(), tiny = _mm_set1_ps(1e-8f), one = _mm_set1_ps(1.0f);
    __m128 sum_r = zero, sum_g = zero, sum_b = zero;
    for (size_t i = cell.first; i < cell.first + cell.count; i += 4) {
      const __m128 dx = _mm_sub_ps(_mm_load_ps(&x_[i]), px);
      const __m128 dy = _mm_sub_ps(_mm_load_ps(&y_[i]), py);
      const __m128 dz = _mm_sub_ps(_mm_load_ps(&z_[i]), pz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      __m128 ok = _mm_and_ps(_mm_cmplt_ps(d2, _mm_load_ps(&r2_[i])), _mm_cmpge_ps(d2, tiny));
      if (!_mm_movemask_ps(ok)) continue;
      const __m128 dist = _mm_sqrt_ps(d2);
      const __m128 inv = _mm_div_ps(one, dist);
      const __m128 lx = _mm_mul_ps(dx, inv), ly = _mm_mul_ps(dy, inv), lz = _mm_mul_ps(dz, inv);
      const __m128 c = _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, lx), _mm_mul_ps(ny, ly)), _mm_mul_ps(nz, lz));
      const __m128 cg = _mm_add_ps(_mm_add_ps(_mm_mul_ps(gx, lx), _mm_mul_ps(gy, ly)), _mm_mul_ps(gz, lz));
      ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpgt_ps(c, zero), _mm_cmpgt_ps(cg, zero)));
      if (!_mm_movemask_ps(ok)) continue;
      const __m128 w = _mm_and_ps(ok, _mm_div_ps(c, d2));  // cos / d^2, 0 where unlit
      sum_r = _mm_add_ps(sum_r, _mm_mul_ps(w, _mm_load_ps(&ir_[i])));
      sum_g = _mm_add_ps(sum_g, _mm_mul_ps(w, _mm_load_ps(&ig_[i])));
      sum_b = _mm_add_ps(sum_b, _mm_mul_ps(w, _mm_load_ps(&ib_[i])));
      if (keep <= 0) continue;
      // Lanes stronger than the weakest kept (or any, while fewer are kept).
      const __m128 strength = _mm_mul_ps(w, _mm_load_ps(&isum_[i]));
      const float floor_strength = strongest->count < keep ? 0.0f : strongest->strength[keep - 1];
      const int better = _mm_movemask_ps(_mm_and_ps(ok, _mm_cmpgt_ps(strength, _mm_set1_ps(floor_strength))));
      if (!better) continue;
      alignas(16) float S[4], W[4], L[3][4], D[4];
      _mm_store_ps(S, strength);
      _mm_store_ps(W, w);
      _mm_store_ps(L[0], lx);
      _mm_store_ps(L[1], ly);
      _mm_store_ps(L[2], lz);
      _mm_store_ps(D, dist);
      for (int k = 0; k < 4; ++k) {
        if (!(better & (1 << k))) continue;
        if (strongest->count == keep && !(S[k] > strongest->strength[keep - 1])) continue;
        // Insert in strength order (ties: the earlier lamp first); the weakest drops out.
        int at = std::min(strongest->count, keep - 1);
        while (at > 0 && strongest->strength[at - 1] < S[k]) {
          strongest->strength[at] = strongest->strength[at - 1];
          strongest->irradiance[at] = strongest->irradiance[at - 1];
          strongest->direction[at] = strongest->direction[at - 1];
          strongest->distance[at] = strongest->distance[at - 1];
          --at;
        }
        const int lamp = lamp_[i + k];
        strongest->strength[at] = S[k];
        strongest->irradiance[at] = W[k] * lamps_[lamp].intensity;
        strongest->direction[at] = Eigen::Vector3f(L[0][k], L[1][k], L[2][k]);
        strongest->distance[at] = D[k];
        strongest->count = std::min(strongest->count + 1, keep);
      }
    }
    *total += Eigen::Vector3f(horizontalSum(sum_r), horizontalSum(sum_g), horizontalSum(sum_b));
  }

 private:
  struct Cell {
    size_t first = 0, count = 0;  // columns, a multiple of four
  };
  template <typename T>
  using Aligned = std::vector<T, Eigen::aligned_allocator<T>>;

  static float horizontalSum(__m128 v) {
    alignas(16) float f[4];
    _mm_store_ps(f, v);
    return (f[0] + f[1]) + (f[2] + f[3]);
  }

  void push(const PointLight& L, float radius, int lamp) {
    x_.push_back(L.position.x());
    y_.push_back(L.position.y());
    z_.push_back(L.position.z());
    r2_.push_back(radius < 0.0f ? -1.0f : radius * radius);
    ir_.push_back(L.intensity.x());
    ig_.push_back(L.intensity.y());
    ib_.push_back(L.intensity.z());
    isum_.push_back(L.intensity.sum());
    lamp_.push_back(lamp);
  }

  const std::vector<PointLight>& lamps_;
  std::vector<Cell> cells_;
  Aligned<float> x_, y_, z_, r2_, ir_, ig_, ib_, isum_;
  std::vector<int> lamp_;
  Eigen::Vector2f lo_ = Eigen::Vector2f::Zero();
  float cell_ = 1.0f;
  int nx_ = 0, ny_ = 0;
};

// What a primary ray found, before the shadow rays.
struct Shading {
  bool hit = false;
  SemanticClass label = SemanticClass::kSky;
  float range = 0.0f;
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  Eigen::Vector3f n = Eigen::Vector3f::Zero();   // shading normal, facing the camera
  Eigen::Vector3f ng = Eigen::Vector3f::Zero();  // geometric normal, facing the camera
  Eigen::Vector3f albedo = Eigen::Vector3f::Zero();
  Eigen::Vector3f radiance = Eigen::Vector3f::Zero();  // emission, and the sky for misses
  Eigen::Vector3f unshadowed = Eigen::Vector3f::Zero();  // lamp light without shadow rays
  // Light that reaches the point if the shadow ray to its source is free.
  std::array<Eigen::Vector3f, 1 + 8> light_irradiance;
  std::array<Eigen::Vector3f, 1 + 8> light_dir;  // unit, towards the light
  std::array<float, 1 + 8> light_dist;
  int lights = 0;
};

}  // namespace

struct Renderer::Impl {
  const Scene& scene;
  EmbreeScene bvh;
  std::vector<MipTexture> textures;
  std::vector<CameraRays> rays;
  LampGrid lamps;

  Impl(const Scene& s, const Rig& rig, float lamp_radius)
      : scene(s), bvh(s), lamps(s.lamps, lamp_radius) {
    textures.reserve(s.textures.size());
    for (const TextureImage& t : s.textures) textures.emplace_back(t);
    for (const RigCamera& c : rig.cameras) rays.emplace_back(*c.model);
  }

  Eigen::Vector3f skyRadiance(const Eigen::Vector3f& d) const {
    if (d.z() < 0.0f) return 0.6f * scene.sky_horizon;
    return scene.sky_horizon + std::sqrt(d.z()) * (scene.sky_zenith - scene.sky_horizon);
  }

  Eigen::Vector3f ambientIrradiance(const Eigen::Vector3f& n) const {
    const float up = 0.5f * (1.0f + n.z());
    return scene.ambient + kPi * (up * scene.sky_zenith + (1.0f - up) * 0.5f * scene.sky_horizon);
  }

  void shadeHit(const RTCRayHit16& rh, int lane, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                const Eigen::Vector3f& ddx, const Eigen::Vector3f& ddy, int shadowed_lamps,
                bool lighting, Shading* s) const {
    const unsigned geom = rh.hit.geomID[lane];
    if (geom == RTC_INVALID_GEOMETRY_ID) {
      s->radiance = skyRadiance(d);
      return;
    }
    const unsigned prim = rh.hit.primID[lane];
    const Mesh& mesh = scene.meshes[geom];
    s->hit = true;
    s->label = mesh.semantic_class;
    const float t = rh.ray.tfar[lane];
    s->range = t;
    s->p = o + t * d;
    if (mesh.semantic_class == SemanticClass::kSky) {
      s->radiance = skyRadiance(d);
      s->hit = false;  // no shading, no shadows
      return;
    }
    const float bu = rh.hit.u[lane], bv = rh.hit.v[lane], bw = 1.0f - bu - bv;
    const uint32_t i0 = mesh.indices[3 * prim], i1 = mesh.indices[3 * prim + 1],
                   i2 = mesh.indices[3 * prim + 2];
    Eigen::Vector3f ng = bvh.geometricNormal(geom, prim);
    if (ng.dot(d) > 0.0f) ng = -ng;
    Eigen::Vector3f n = ng;
    if (!mesh.normals.empty()) {
      n = (bw * mesh.normals[i0] + bu * mesh.normals[i1] + bv * mesh.normals[i2]);
      const float len = n.norm();
      n = len > 0.0f ? Eigen::Vector3f(n / len) : ng;
      if (n.dot(ng) < 0.0f) n = -n;
    }
    s->n = n;
    s->ng = ng;

    const Material* mat = mesh.material >= 0 ? &scene.materials[mesh.material] : nullptr;
    Eigen::Vector3f albedo = mat ? mat->base_colour : Eigen::Vector3f::Ones();
    if (mat && mat->base_colour_texture >= 0 && !mesh.uvs.empty()) {
      const Eigen::Vector2f uv = bw * mesh.uvs[i0] + bu * mesh.uvs[i1] + bv * mesh.uvs[i2];
      // The neighbouring pixels' rays meet the hit's tangent plane at p + dp; their texture
      // coordinates differ by duv_dp * dp.
      const float dn = d.dot(ng);
      Eigen::Vector2f duv_dx = Eigen::Vector2f::Zero(), duv_dy = Eigen::Vector2f::Zero();
      if (std::abs(dn) > 1e-6f) {
        const Eigen::Vector3f dpdx = t * (ddx - (ddx.dot(ng) / dn) * d);
        const Eigen::Vector3f dpdy = t * (ddy - (ddy.dot(ng) / dn) * d);
        const auto& M = bvh.dUvDp(geom, prim);
        duv_dx = M * dpdx;
        duv_dy = M * dpdy;
      } else {
        duv_dx = duv_dy = Eigen::Vector2f::Constant(kInf);
      }
      albedo = albedo.cwiseProduct(textures[mat->base_colour_texture].sample(
          uv, duv_dx, duv_dy, mat->wrap_s, mat->wrap_t));
    }
    s->albedo = albedo;
    if (mat) s->radiance = mat->emissive;
    s->lights = 0;
    if (!lighting) return;

    // The lights, each to be confirmed by a shadow ray.
    for (const DirectionalLight& sun : scene.suns) {
      if (s->lights >= 1) break;  // one sun
      const float c = n.dot(sun.direction_to_light);
      if (c <= 0.0f || ng.dot(sun.direction_to_light) <= 0.0f) continue;
      s->light_irradiance[s->lights] = c * sun.irradiance;
      s->light_dir[s->lights] = sun.direction_to_light;
      s->light_dist[s->lights] = kInf;
      ++s->lights;
    }
    // The strongest `shadowed_lamps` lamps get shadow rays; the others light unshadowed.
    Eigen::Vector3f lamp_total = Eigen::Vector3f::Zero();
    LampGrid::Strongest strongest;
    lamps.light(s->p, n, ng, shadowed_lamps, &lamp_total, &strongest);
    for (int k = 0; k < strongest.count; ++k) {
      s->light_irradiance[s->lights] = strongest.irradiance[k];
      s->light_dir[s->lights] = strongest.direction[k];
      s->light_dist[s->lights] = strongest.distance[k];
      ++s->lights;
      lamp_total -= strongest.irradiance[k];
    }
    s->unshadowed = lamp_total.cwiseMax(0.0f);  // rounding can leave -1e-9 where all are kept
  }
};

Renderer::Renderer(const Scene& scene, const Rig& rig, const RenderOptions& options)
    : rig_(rig), options_(options) {
  VILIVO_CHECK(options.shadowed_lamps >= 0 && options.shadowed_lamps <= 8);
  FlushDenormals ftz;
  impl_ = std::make_unique<Impl>(scene, rig, options.lamp_radius);
}

Renderer::~Renderer() = default;

double Renderer::bvhBuildMilliseconds() const { return impl_->bvh.buildMilliseconds(); }

CameraImages Renderer::renderCamera(size_t camera, const Eigen::Isometry3d& T_W_B,
                                    uint64_t frame_index, RenderStats* stats) const {
  const RigCamera& cam = rig_.cameras.at(camera);
  const CameraRays& rays = impl_->rays[camera];
  const int W = rays.width(), H = rays.height();
  CameraImages out;
  out.camera = cam.name;
  out.rgb = cv::Mat(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
  out.label = cv::Mat(H, W, CV_8UC1, cv::Scalar(0));
  if (options_.depth) out.range_mm = cv::Mat(H, W, CV_16UC1, cv::Scalar(0));

  const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C;
  const Eigen::Matrix3f R = T_W_C.linear().cast<float>();
  const Eigen::Vector3f o = T_W_C.translation().cast<float>();
  const float theta_max = static_cast<float>(cam.model->maxTheta());
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  std::atomic<uint64_t> primary{0}, shadow{0};
  const Impl& impl = *impl_;
  const RenderOptions& opt = options_;
  const uint64_t noise_prefix = SensorModel::noisePrefix(opt.seed, frame_index, camera);

  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
    FlushDenormals ftz;
    uint64_t n_primary = 0, n_shadow = 0;
    RTCIntersectContext ctx;
    for (int tile = r.begin(); tile != r.end(); ++tile) {
      const int tx = (tile % tiles_x) * kTile, ty = (tile / tiles_x) * kTile;
      for (int sub = 0; sub < 4; ++sub) {
        const int bx = tx + (sub % 2) * 4, by = ty + (sub / 2) * 4;
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        int px[kPacket], py[kPacket];
        Eigen::Vector3f dir[kPacket];
        int active = 0;
        for (int i = 0; i < kPacket; ++i) {
          px[i] = bx + i % 4;
          py[i] = by + i / 4;
          valid[i] = 0;
          rh.ray.tnear[i] = 0.0f;
          rh.ray.tfar[i] = -kInf;  // inactive lanes
          rh.ray.mask[i] = kMaskCamera;
          rh.ray.flags[i] = 0;
          rh.ray.time[i] = 0.0f;
          rh.ray.id[i] = i;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
          if (px[i] >= W || py[i] >= H || !rays.valid(px[i], py[i])) continue;
          dir[i] = R * rays.bearing(px[i], py[i]);
          rh.ray.org_x[i] = o.x();
          rh.ray.org_y[i] = o.y();
          rh.ray.org_z[i] = o.z();
          rh.ray.dir_x[i] = dir[i].x();
          rh.ray.dir_y[i] = dir[i].y();
          rh.ray.dir_z[i] = dir[i].z();
          rh.ray.tfar[i] = kInf;
          valid[i] = -1;
          ++active;
        }
        if (active == 0) continue;
        n_primary += active;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcIntersect16(valid, impl.bvh.handle(), &ctx, &rh);

        Shading sh[kPacket];
        int max_lights = 0;
        for (int i = 0; i < kPacket; ++i) {
          if (!valid[i]) continue;
          impl.shadeHit(rh, i, o, dir[i], R * rays.dBearingDx(px[i], py[i]),
                        R * rays.dBearingDy(px[i], py[i]), opt.shadowed_lamps, opt.lighting, &sh[i]);
          max_lights = std::max(max_lights, sh[i].hit ? sh[i].lights : 0);
        }
        // One packet of shadow rays per light slot.
        bool visible[kPacket][1 + 8];
        for (int k = 0; k < max_lights; ++k) {
          alignas(64) RTCRay16 sr;
          alignas(64) int svalid[kPacket];
          int any = 0;
          for (int i = 0; i < kPacket; ++i) {
            svalid[i] = 0;
            sr.tnear[i] = 0.0f;
            sr.tfar[i] = -kInf;
            sr.mask[i] = kMaskShadow;
            sr.flags[i] = 0;
            sr.time[i] = 0.0f;
            sr.id[i] = i;
            visible[i][k] = false;
            if (!valid[i] || !sh[i].hit || k >= sh[i].lights) continue;
            const Eigen::Vector3f org = sh[i].p + (2e-3f * std::max(1.0f, sh[i].range * 1e-3f)) * sh[i].ng;
            sr.org_x[i] = org.x();
            sr.org_y[i] = org.y();
            sr.org_z[i] = org.z();
            sr.dir_x[i] = sh[i].light_dir[k].x();
            sr.dir_y[i] = sh[i].light_dir[k].y();
            sr.dir_z[i] = sh[i].light_dir[k].z();
            sr.tfar[i] = std::isinf(sh[i].light_dist[k]) ? kInf : sh[i].light_dist[k] - 1e-3f;
            svalid[i] = -1;
            ++any;
          }
          if (!any) continue;
          n_shadow += any;
          rtcInitIntersectContext(&ctx);
          ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // one light, a 4 x 4 block of points
          rtcOccluded16(svalid, impl.bvh.handle(), &ctx, &sr);
          for (int i = 0; i < kPacket; ++i)
            if (svalid[i]) visible[i][k] = sr.tfar[i] >= 0.0f;
        }

        for (int i = 0; i < kPacket; ++i) {
          if (!valid[i]) continue;
          const int x = px[i], y = py[i];
          const Shading& s = sh[i];
          Eigen::Vector3f L = s.radiance;
          if (s.hit && !opt.lighting) {
            L += s.albedo;
          } else if (s.hit) {
            Eigen::Vector3f E = impl.ambientIrradiance(s.n) + s.unshadowed;
            for (int k = 0; k < s.lights; ++k)
              if (visible[i][k]) E += s.light_irradiance[k];
            L += kInvPi * s.albedo.cwiseProduct(E);
          }
          opt.sensor.exposePixel(L, rays.theta(x, y), theta_max, noise_prefix,
                                 static_cast<uint64_t>(y) * W + x, out.rgb.ptr<uint8_t>(y) + 3 * x);
          out.label.at<uint8_t>(y, x) = static_cast<uint8_t>(s.label);
          if (opt.depth && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID)
            out.range_mm.at<uint16_t>(y, x) = static_cast<uint16_t>(
                std::min(65535.0f, std::round(1000.0f * s.range)));
        }
      }
    }
    primary += n_primary;
    shadow += n_shadow;
  });
  if (stats) {
    stats->primary_rays += primary;
    stats->shadow_rays += shadow;
  }
  return out;
}

cv::Mat Renderer::freeSpace(const Eigen::Isometry3d& T_W_B) const {
  const VehicleParams& v = rig_.vehicle;
  const BevGrid grid(v.footprintCentre());
  const int N = grid.size();
  cv::Mat out(N, N, CV_8UC1, cv::Scalar(kBevOccupied));
  const float top = options_.free_space_clearance;
  const Impl& impl = *impl_;
  tbb::parallel_for(tbb::blocked_range<int>(0, N), [&](const tbb::blocked_range<int>& r) {
    FlushDenormals ftz;
    RTCIntersectContext ctx;
    for (int row = r.begin(); row != r.end(); ++row) {
      for (int col0 = 0; col0 < N; col0 += kPacket) {
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        for (int i = 0; i < kPacket; ++i) {
          const int col = col0 + i;
          valid[i] = 0;
          rh.ray.tnear[i] = 0.0f;
          rh.ray.tfar[i] = -kInf;
          rh.ray.mask[i] = kMaskFreeSpace;
          rh.ray.flags[i] = 0;
          rh.ray.time[i] = 0.0f;
          rh.ray.id[i] = i;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
          if (col >= N) continue;
          const Eigen::Vector2d p_B = grid.pixelToBase(Eigen::Vector2d(col, row));
          if (p_B.x() >= -v.rear_overhang && p_B.x() <= v.length - v.rear_overhang &&
              std::abs(p_B.y()) <= 0.5 * v.width) {
            out.at<uint8_t>(row, col) = kBevEgo;
            continue;
          }
          // A vertical ray down from the clearance height above the ground point.
          const Eigen::Vector3d o_W = T_W_B * Eigen::Vector3d(p_B.x(), p_B.y(), top);
          const Eigen::Vector3d d_W = T_W_B.linear() * Eigen::Vector3d(0, 0, -1);
          rh.ray.org_x[i] = static_cast<float>(o_W.x());
          rh.ray.org_y[i] = static_cast<float>(o_W.y());
          rh.ray.org_z[i] = static_cast<float>(o_W.z());
          rh.ray.dir_x[i] = static_cast<float>(d_W.x());
          rh.ray.dir_y[i] = static_cast<float>(d_W.y());
          rh.ray.dir_z[i] = static_cast<float>(d_W.z());
          rh.ray.tfar[i] = top + 1.0f;
          valid[i] = -1;
        }
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcIntersect16(valid, impl.bvh.handle(), &ctx, &rh);
        for (int i = 0; i < kPacket; ++i) {
          if (!valid[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
          if (isFreeSpace(impl.scene.meshes[rh.hit.geomID[i]].semantic_class))
            out.at<uint8_t>(row, col0 + i) = kBevFree;
        }
      }
    }
  });
  return out;
}

RenderedFrame Renderer::render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index) const {
  RenderedFrame f;
  for (size_t c = 0; c < rig_.cameras.size(); ++c)
    f.cameras.push_back(renderCamera(c, T_W_B, frame_index));
  if (options_.free_space) f.free_space = freeSpace(T_W_B);
  return f;
}

}  // namespace vilivo::sim
