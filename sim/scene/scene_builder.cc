#include "sim/scene/scene_builder.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "sim/scene/gltf_convert.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace gc = gltf_convert;

namespace {

Eigen::Vector3f unitNormal(const Eigen::Vector3d& n) {
  Eigen::Vector3f out;
  VILIVO_CHECK_MSG(gc::unitNormal(n, &out), "a normal of zero length or not finite");
  return out;
}

int wrapCode(WrapMode m) {
  switch (m) {
    case WrapMode::kClampToEdge:
      return TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    case WrapMode::kMirroredRepeat:
      return TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT;
    case WrapMode::kRepeat:
    default:
      return TINYGLTF_TEXTURE_WRAP_REPEAT;
  }
}

tinygltf::Value rgbValue(const Eigen::Vector3f& v) {
  tinygltf::Value::Array a;
  for (int i = 0; i < 3; ++i) a.emplace_back(static_cast<double>(v[i]));
  return tinygltf::Value(std::move(a));
}

// Keeps the URI the builder gave an image (its PNG file is already written).
bool keepImageUri(const std::string* /*basepath*/, const std::string* /*filename*/,
                  const tinygltf::Image* image, bool /*embed*/, std::string* out_uri, void*) {
  *out_uri = image->uri;
  return true;
}

std::string lowerExtension(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::vector<uint8_t> encodePng(const TextureImage& t) {
  cv::Mat rgb(t.height, t.width, t.channels == 4 ? CV_8UC4 : CV_8UC3,
              const_cast<uint8_t*>(t.pixels.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, t.channels == 4 ? cv::COLOR_RGBA2BGRA : cv::COLOR_RGB2BGR);
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", bgr, png, {cv::IMWRITE_PNG_COMPRESSION, 3}))
    throw std::runtime_error("PNG encoding failed for texture " + t.name);
  return png;
}

// Builds the glTF buffer: views are 4-byte aligned.
class BufferWriter {
 public:
  explicit BufferWriter(tinygltf::Model* model) : model_(model) {}

  int addView(const void* data, size_t bytes, int target) {
    std::vector<unsigned char>& buf = model_->buffers[0].data;
    while (buf.size() % 4) buf.push_back(0);
    tinygltf::BufferView bv;
    bv.buffer = 0;
    bv.byteOffset = buf.size();
    bv.byteLength = bytes;
    bv.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    model_->bufferViews.push_back(std::move(bv));
    return static_cast<int>(model_->bufferViews.size() - 1);
  }

  int addAccessor(const void* data, size_t count, int component_type, int type, size_t elem_bytes,
                  int target) {
    tinygltf::Accessor a;
    a.bufferView = addView(data, count * elem_bytes, target);
    a.byteOffset = 0;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    model_->accessors.push_back(std::move(a));
    return static_cast<int>(model_->accessors.size() - 1);
  }

 private:
  tinygltf::Model* model_;
};

}  // namespace

SceneBuilder::SceneBuilder(std::string name) { scene_.name = std::move(name); }

int SceneBuilder::addTexture(const std::string& name, int width, int height, int channels,
                             const std::vector<uint8_t>& pixels) {
  VILIVO_CHECK_MSG(!name.empty(), "a texture needs a name");
  VILIVO_CHECK(width > 0 && height > 0);
  VILIVO_CHECK(channels == 1 || channels == 3 || channels == 4);
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  VILIVO_CHECK_MSG(pixels.size() == n * static_cast<size_t>(channels),
                   "texture " << name << ": " << pixels.size() << " bytes for " << width << " x "
                              << height << " x " << channels);
  for (const TextureImage& t : scene_.textures)
    VILIVO_CHECK_MSG(t.name != name, "texture name used twice: " << name);
  TextureImage t;
  t.name = name;
  t.width = width;
  t.height = height;
  t.channels = channels == 4 ? 4 : 3;
  if (channels == 1) {
    t.pixels.resize(n * 3);
    for (size_t i = 0; i < n; ++i) t.pixels[3 * i] = t.pixels[3 * i + 1] = t.pixels[3 * i + 2] = pixels[i];
  } else {
    t.pixels = pixels;
  }
  scene_.textures.push_back(std::move(t));
  return static_cast<int>(scene_.textures.size() - 1);
}

int SceneBuilder::addTexture(const std::string& name, const cv::Mat& image) {
  VILIVO_CHECK_MSG(image.depth() == CV_8U && (image.channels() == 1 || image.channels() == 3 ||
                                              image.channels() == 4),
                   "texture " << name << ": an 8-bit image with 1, 3 or 4 channels");
  cv::Mat rgb;
  if (image.channels() == 3) cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  else if (image.channels() == 4) cv::cvtColor(image, rgb, cv::COLOR_BGRA2RGBA);
  else rgb = image.isContinuous() ? image : image.clone();
  if (!rgb.isContinuous()) rgb = rgb.clone();
  std::vector<uint8_t> px(rgb.data, rgb.data + rgb.total() * rgb.elemSize());
  return addTexture(name, rgb.cols, rgb.rows, rgb.channels(), px);
}

int SceneBuilder::addMaterial(const Material& material) {
  Material m = material;
  VILIVO_CHECK_MSG(m.base_colour_texture >= -1 &&
                       m.base_colour_texture < static_cast<int>(scene_.textures.size()),
                   "material " << m.name << ": texture " << m.base_colour_texture);
  VILIVO_CHECK_MSG(m.base_colour.allFinite() && m.base_colour.minCoeff() >= 0,
                   "material " << m.name << ": base colour");
  VILIVO_CHECK_MSG(m.emissive.allFinite() && m.emissive.minCoeff() >= 0,
                   "material " << m.name << ": emissive");
  VILIVO_CHECK_MSG(std::isfinite(m.roughness) && m.roughness >= 0 && m.roughness <= 1,
                   "material " << m.name << ": roughness " << m.roughness << " (0 to 1)");
  if (m.base_colour_texture < 0) m.wrap_s = m.wrap_t = WrapMode::kRepeat;
  std::array<double, 3> e;
  double strength;
  gc::splitColour(m.emissive, 1.0, &e, &strength);
  m.emissive = gc::combineColour(e, strength);
  scene_.materials.push_back(std::move(m));
  return static_cast<int>(scene_.materials.size() - 1);
}

int SceneBuilder::addMaterial(const std::string& name, const Eigen::Vector3f& base_colour,
                              int texture, const Eigen::Vector3f& emissive) {
  Material m;
  m.name = name;
  m.base_colour = base_colour;
  m.base_colour_texture = texture;
  m.emissive = emissive;
  return addMaterial(m);
}

int SceneBuilder::addMesh(const std::string& name, SemanticClass semantic_class,
                          std::vector<Eigen::Vector3f> positions,
                          std::vector<Eigen::Vector3f> normals, std::vector<Eigen::Vector2f> uvs,
                          std::vector<uint32_t> indices, int material,
                          const Eigen::Affine3f& transform) {
  VILIVO_CHECK_MSG(!positions.empty() && !indices.empty() && indices.size() % 3 == 0,
                   "mesh " << name << ": needs vertices and whole triangles");
  VILIVO_CHECK_MSG(normals.empty() || normals.size() == positions.size(),
                   "mesh " << name << ": one normal per position");
  VILIVO_CHECK_MSG(uvs.empty() || uvs.size() == positions.size(),
                   "mesh " << name << ": one uv per position");
  VILIVO_CHECK_MSG(material >= -1 && material < static_cast<int>(scene_.materials.size()),
                   "mesh " << name << ": material " << material);
  VILIVO_CHECK_MSG(semantic_class != SemanticClass::kInvalid,
                   "mesh " << name << ": the invalid class is for label images only");
  for (uint32_t i : indices)
    VILIVO_CHECK_MSG(i < positions.size(), "mesh " << name << ": index " << i);
  for (const Eigen::Vector2f& uv : uvs) VILIVO_CHECK_MSG(uv.allFinite(), "mesh " << name << ": uv");

  const Eigen::Matrix4d m = transform.matrix().cast<double>();
  const bool identity = m.isIdentity(0.0);
  const Eigen::Matrix3d lin = m.block<3, 3>(0, 0);
  const Eigen::Vector3d t = m.block<3, 1>(0, 3);
  const double det = lin.determinant();
  VILIVO_CHECK_MSG(std::abs(det) > 1e-300, "mesh " << name << ": singular transform");
  const Eigen::Matrix3d nm = lin.inverse().transpose();
  for (Eigen::Vector3f& p : positions) {
    if (!identity) p = (lin * p.cast<double>() + t).cast<float>();
    VILIVO_CHECK_MSG(p.allFinite(), "mesh " << name << ": position not finite");
  }
  for (Eigen::Vector3f& n : normals) {
    Eigen::Vector3d d = n.cast<double>();
    if (!identity) d = nm * d;
    n = unitNormal(d);
  }
  if (det < 0)
    for (size_t i = 0; i + 2 < indices.size(); i += 3) std::swap(indices[i + 1], indices[i + 2]);

  Mesh mesh;
  const int index = static_cast<int>(scene_.meshes.size());
  const std::string node_name = name.empty() ? "nodes[" + std::to_string(index) + "]" : name;
  const std::string mesh_name = name.empty() ? "meshes[" + std::to_string(index) + "]" : name;
  mesh.name = node_name + "/" + mesh_name + "/0";
  mesh.semantic_class = semantic_class;
  mesh.material = material;
  mesh.positions = std::move(positions);
  mesh.normals = std::move(normals);
  mesh.uvs = std::move(uvs);
  mesh.indices = std::move(indices);
  scene_.meshes.push_back(std::move(mesh));
  mesh_names_.push_back(name);
  return index;
}

int SceneBuilder::addQuad(const std::string& name, const Eigen::Vector3f& p0,
                          const Eigen::Vector3f& p1, const Eigen::Vector3f& p2,
                          const Eigen::Vector3f& p3, SemanticClass semantic_class, int material,
                          float uv_metres) {
  VILIVO_CHECK(uv_metres > 0);
  Eigen::Vector3f n = (p1 - p0).cross(p3 - p0);
  VILIVO_CHECK_MSG(n.norm() > 0, "quad " << name << ": degenerate");
  n.normalize();
  const float u = (p1 - p0).norm() / uv_metres, v = (p3 - p0).norm() / uv_metres;
  return addMesh(name, semantic_class, {p0, p1, p2, p3}, {n, n, n, n},
                 {{0, 0}, {u, 0}, {u, v}, {0, v}}, {0, 1, 2, 0, 2, 3}, material);
}

int SceneBuilder::addGroundQuad(const std::string& name, const Eigen::Vector2f& lo,
                                const Eigen::Vector2f& hi, float z, SemanticClass semantic_class,
                                int material, float uv_metres) {
  VILIVO_CHECK(uv_metres > 0 && hi.x() > lo.x() && hi.y() > lo.y());
  std::vector<Eigen::Vector3f> p = {{lo.x(), lo.y(), z}, {hi.x(), lo.y(), z},
                                    {hi.x(), hi.y(), z}, {lo.x(), hi.y(), z}};
  std::vector<Eigen::Vector2f> uv;
  for (const Eigen::Vector3f& q : p) uv.emplace_back(q.x() / uv_metres, -q.y() / uv_metres);
  const Eigen::Vector3f up(0, 0, 1);
  return addMesh(name, semantic_class, std::move(p), {up, up, up, up}, std::move(uv),
                 {0, 1, 2, 0, 2, 3}, material);
}

int SceneBuilder::addBox(const std::string& name, const Eigen::Vector3f& centre,
                         const Eigen::Vector3f& size, float yaw, SemanticClass semantic_class,
                         int material, float uv_metres) {
  VILIVO_CHECK(uv_metres > 0 && size.minCoeff() > 0);
  const Eigen::Vector3f h = size / 2;
  std::vector<Eigen::Vector3f> pos, nrm;
  std::vector<Eigen::Vector2f> uv;
  std::vector<uint32_t> idx;
  pos.reserve(24);
  nrm.reserve(24);
  uv.reserve(24);
  idx.reserve(36);
  // Each face: outward normal n, and in-face axes a, b with a x b = n.
  auto face = [&](const Eigen::Vector3f& n, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                  float ha, float hb, float hn) {
    const uint32_t base = static_cast<uint32_t>(pos.size());
    const float sa[4] = {-1, 1, 1, -1}, sb[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      pos.push_back(n * hn + a * (sa[k] * ha) + b * (sb[k] * hb));
      nrm.push_back(n);
      uv.emplace_back((sa[k] + 1) * ha / uv_metres, (1 - sb[k]) * hb / uv_metres);
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) idx.push_back(base + i);
  };
  const Eigen::Vector3f X = Eigen::Vector3f::UnitX(), Y = Eigen::Vector3f::UnitY(),
                        Z = Eigen::Vector3f::UnitZ();
  face(X, Y, Z, h.y(), h.z(), h.x());
  face(-X, -Y, Z, h.y(), h.z(), h.x());
  face(Y, -X, Z, h.x(), h.z(), h.y());
  face(-Y, X, Z, h.x(), h.z(), h.y());
  face(Z, X, Y, h.x(), h.y(), h.z());
  face(-Z, X, -Y, h.x(), h.y(), h.z());
  Eigen::Affine3f T = Eigen::Translation3f(centre) * Eigen::AngleAxisf(yaw, Z);
  return addMesh(name, semantic_class, std::move(pos), std::move(nrm), std::move(uv),
                 std::move(idx), material, T);
}

void SceneBuilder::addSun(const Eigen::Vector3f& direction_to_light,
                          const Eigen::Vector3f& irradiance) {
  VILIVO_CHECK(direction_to_light.allFinite() && direction_to_light.norm() > 0);
  VILIVO_CHECK(irradiance.allFinite() && irradiance.minCoeff() >= 0);
  SunRecord r;
  r.rotation = gc::rotationForLight(direction_to_light);
  gc::splitColour(irradiance, 0.0, &r.colour, &r.intensity);
  DirectionalLight sun;
  // As the loader computes it from the node's rotation (normalised again as the loader does).
  Eigen::Matrix4d world = gc::trsMatrix(Eigen::Vector3d::Zero(), r.rotation.normalized(),
                                        Eigen::Vector3d::Ones());
  VILIVO_CHECK(gc::directionToLight(world, &sun.direction_to_light));
  sun.irradiance = gc::combineColour(r.colour, r.intensity);
  scene_.suns.push_back(sun);
  sun_records_.push_back(r);
}

void SceneBuilder::addLamp(const Eigen::Vector3f& position, const Eigen::Vector3f& intensity,
                           float range) {
  VILIVO_CHECK(position.allFinite() && intensity.allFinite() && intensity.minCoeff() >= 0);
  VILIVO_CHECK(std::isfinite(range) && range >= 0);
  LampRecord r;
  gc::splitColour(intensity, 0.0, &r.colour, &r.intensity);
  PointLight lamp;
  lamp.position = position;
  lamp.intensity = gc::combineColour(r.colour, r.intensity);
  lamp.range = range;
  scene_.lamps.push_back(lamp);
  lamp_records_.push_back(r);
}

void SceneBuilder::setSky(const Eigen::Vector3f& zenith, const Eigen::Vector3f& horizon,
                          const Eigen::Vector3f& ambient) {
  for (const Eigen::Vector3f* v : {&zenith, &horizon, &ambient})
    VILIVO_CHECK(v->allFinite() && v->minCoeff() >= 0);
  scene_.sky_zenith = zenith;
  scene_.sky_horizon = horizon;
  scene_.ambient = ambient;
}

void SceneBuilder::setDefaultClass(SemanticClass semantic_class) {
  VILIVO_CHECK(semantic_class != SemanticClass::kInvalid);
  default_class_ = semantic_class;
}

namespace {

// The textures that some material uses, in order, and the new index of each old one.
std::vector<int> usedTextures(const Scene& s, int* count) {
  std::vector<int> remap(s.textures.size(), -1);
  for (const Material& m : s.materials)
    if (m.base_colour_texture >= 0) remap[static_cast<size_t>(m.base_colour_texture)] = 0;
  int n = 0;
  for (int& r : remap)
    if (r == 0) r = n++;
  *count = n;
  return remap;
}

}  // namespace

Scene SceneBuilder::scene() const {
  Scene s = scene_;
  int n;
  std::vector<int> remap = usedTextures(scene_, &n);
  if (n != static_cast<int>(s.textures.size())) {
    std::vector<TextureImage> kept;
    for (size_t i = 0; i < s.textures.size(); ++i)
      if (remap[i] >= 0) kept.push_back(s.textures[i]);
    s.textures = std::move(kept);
    for (Material& m : s.materials)
      if (m.base_colour_texture >= 0)
        m.base_colour_texture = remap[static_cast<size_t>(m.base_colour_texture)];
  }
  return s;
}

void SceneBuilder::write(const std::string& path) const {
  const std::string ext = lowerExtension(path);
  if (ext != "glb" && ext != "gltf")
    throw InputError(path, "", "a .gltf or .glb file name", "." + ext);
  const bool binary = ext == "glb";
  const Scene s = scene();
  size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::string stem = base.substr(0, base.size() - ext.size() - 1);

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "vilivo SceneBuilder";
  model.buffers.emplace_back();
  if (!binary) model.buffers[0].uri = stem + ".bin";
  BufferWriter bw(&model);

  // Images and textures (one glTF texture per image and wrap modes).
  for (size_t i = 0; i < s.textures.size(); ++i) {
    const TextureImage& t = s.textures[i];
    std::vector<uint8_t> png = encodePng(t);
    tinygltf::Image img;
    img.name = t.name;
    if (binary) {
      img.bufferView = bw.addView(png.data(), png.size(), 0);
      img.mimeType = "image/png";
    } else {
      img.uri = stem + "_" + std::to_string(i) + ".png";
      std::ofstream f(dir + img.uri, std::ios::binary);
      f.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
      if (!f) throw InputError(dir + img.uri, "", "a writable file");
    }
    model.images.push_back(std::move(img));
  }
  std::map<std::tuple<int, int, int>, int> texture_index;
  bool emissive_strength_used = false;
  for (const Material& m : s.materials) {
    tinygltf::Material gm;
    gm.name = m.name;
    gm.pbrMetallicRoughness.baseColorFactor = {m.base_colour.x(), m.base_colour.y(),
                                               m.base_colour.z(), 1.0};
    gm.pbrMetallicRoughness.metallicFactor = 0.0;
    gm.pbrMetallicRoughness.roughnessFactor = m.roughness;
    if (m.base_colour_texture >= 0) {
      auto key = std::make_tuple(m.base_colour_texture, wrapCode(m.wrap_s), wrapCode(m.wrap_t));
      auto it = texture_index.find(key);
      if (it == texture_index.end()) {
        tinygltf::Sampler smp;
        smp.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        smp.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        smp.wrapS = std::get<1>(key);
        smp.wrapT = std::get<2>(key);
        model.samplers.push_back(smp);
        tinygltf::Texture tex;
        tex.sampler = static_cast<int>(model.samplers.size() - 1);
        tex.source = m.base_colour_texture;
        model.textures.push_back(tex);
        it = texture_index.emplace(key, static_cast<int>(model.textures.size() - 1)).first;
      }
      gm.pbrMetallicRoughness.baseColorTexture.index = it->second;
    }
    std::array<double, 3> e;
    double strength;
    gc::splitColour(m.emissive, 1.0, &e, &strength);
    if (e[0] != 0 || e[1] != 0 || e[2] != 0) gm.emissiveFactor = {e[0], e[1], e[2]};
    if (strength != 1.0) {
      tinygltf::Value::Object o;
      o["emissiveStrength"] = tinygltf::Value(strength);
      gm.extensions["KHR_materials_emissive_strength"] = tinygltf::Value(std::move(o));
      emissive_strength_used = true;
    }
    model.materials.push_back(std::move(gm));
  }
  if (emissive_strength_used) model.extensionsUsed.push_back("KHR_materials_emissive_strength");

  tinygltf::Scene gs;
  gs.name = s.name;
  for (size_t i = 0; i < s.meshes.size(); ++i) {
    const Mesh& m = s.meshes[i];
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.material = m.material;
    int pa = bw.addAccessor(m.positions.data(), m.positions.size(), TINYGLTF_COMPONENT_TYPE_FLOAT,
                            TINYGLTF_TYPE_VEC3, 12, TINYGLTF_TARGET_ARRAY_BUFFER);
    Eigen::Vector3f lo = m.positions[0], hi = m.positions[0];
    for (const Eigen::Vector3f& p : m.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    model.accessors[static_cast<size_t>(pa)].minValues = {lo.x(), lo.y(), lo.z()};
    model.accessors[static_cast<size_t>(pa)].maxValues = {hi.x(), hi.y(), hi.z()};
    prim.attributes["POSITION"] = pa;
    if (!m.normals.empty())
      prim.attributes["NORMAL"] =
          bw.addAccessor(m.normals.data(), m.normals.size(), TINYGLTF_COMPONENT_TYPE_FLOAT,
                         TINYGLTF_TYPE_VEC3, 12, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (!m.uvs.empty())
      prim.attributes["TEXCOORD_0"] =
          bw.addAccessor(m.uvs.data(), m.uvs.size(), TINYGLTF_COMPONENT_TYPE_FLOAT,
                         TINYGLTF_TYPE_VEC2, 8, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (m.positions.size() < 65535) {
      std::vector<uint16_t> i16(m.indices.begin(), m.indices.end());
      prim.indices = bw.addAccessor(i16.data(), i16.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                    TINYGLTF_TYPE_SCALAR, 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    } else {
      prim.indices = bw.addAccessor(m.indices.data(), m.indices.size(),
                                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 4,
                                    TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
    tinygltf::Mesh gmesh;
    gmesh.name = mesh_names_[i];
    gmesh.primitives.push_back(std::move(prim));
    model.meshes.push_back(std::move(gmesh));
    tinygltf::Node node;
    node.name = mesh_names_[i];
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    tinygltf::Value::Object extras;
    extras["vilivo_class"] = tinygltf::Value(std::string(semanticClassName(m.semantic_class)));
    node.extras = tinygltf::Value(std::move(extras));
    model.nodes.push_back(std::move(node));
    gs.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  for (size_t i = 0; i < sun_records_.size(); ++i) {
    const SunRecord& r = sun_records_[i];
    tinygltf::Light l;
    l.name = "sun_" + std::to_string(i);
    l.type = "directional";
    l.color = {r.colour[0], r.colour[1], r.colour[2]};
    l.intensity = r.intensity;
    model.lights.push_back(l);
    tinygltf::Node node;
    node.name = l.name;
    node.rotation = {r.rotation.x(), r.rotation.y(), r.rotation.z(), r.rotation.w()};
    tinygltf::Value::Object o;
    o["light"] = tinygltf::Value(static_cast<int>(model.lights.size() - 1));
    node.extensions["KHR_lights_punctual"] = tinygltf::Value(std::move(o));
    model.nodes.push_back(std::move(node));
    gs.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  for (size_t i = 0; i < lamp_records_.size(); ++i) {
    const LampRecord& r = lamp_records_[i];
    const PointLight& p = s.lamps[i];
    tinygltf::Light l;
    l.name = "lamp_" + std::to_string(i);
    l.type = "point";
    l.color = {r.colour[0], r.colour[1], r.colour[2]};
    l.intensity = r.intensity;
    l.range = p.range;
    model.lights.push_back(l);
    tinygltf::Node node;
    node.name = l.name;
    node.translation = {p.position.x(), p.position.y(), p.position.z()};
    tinygltf::Value::Object o;
    o["light"] = tinygltf::Value(static_cast<int>(model.lights.size() - 1));
    node.extensions["KHR_lights_punctual"] = tinygltf::Value(std::move(o));
    model.nodes.push_back(std::move(node));
    gs.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }

  tinygltf::Value::Object vil;
  if (default_class_)
    vil["default_class"] = tinygltf::Value(std::string(semanticClassName(*default_class_)));
  vil["sky_zenith"] = rgbValue(s.sky_zenith);
  vil["sky_horizon"] = rgbValue(s.sky_horizon);
  vil["ambient"] = rgbValue(s.ambient);
  tinygltf::Value::Object extras;
  extras["vilivo"] = tinygltf::Value(std::move(vil));
  gs.extras = tinygltf::Value(std::move(extras));
  model.scenes.push_back(std::move(gs));
  model.defaultScene = 0;

  tinygltf::TinyGLTF gltf;
  gltf.SetImageWriter(&keepImageUri, nullptr);
  if (binary) {
    std::ostringstream os;
    if (!gltf.WriteGltfSceneToStream(&model, os, false, true))
      throw InputError(path, "", "a glTF file that tinygltf can write");
    std::ofstream f(path, std::ios::binary);
    const std::string bytes = os.str();
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();
    if (!f) throw InputError(path, "", "a writable file");
  } else {
    if (!gltf.WriteGltfSceneToFile(&model, path, false, false, true, false))
      throw InputError(path, "", "a writable file (and " + stem + ".bin beside it)");
  }
}

}  // namespace vilivo::sim
