#include "sim/scene/gltf_loader.h"

#include <stb_image.h>
#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "sim/scene/gltf_convert.h"
#include "vilivo/core/error.h"
#include "vilivo/core/path_policy.h"

namespace vilivo::sim {

namespace {

namespace gc = gltf_convert;

// Largest texture accepted: 2^26 pixels (8192 x 8192), 32768 on a side.
constexpr uint64_t kMaxTexturePixels = uint64_t(1) << 26;
constexpr int kMaxTextureSide = 32768;

const char* const kSupportedExtensions[] = {"KHR_lights_punctual",
                                            "KHR_materials_emissive_strength"};

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string validClassNames() {
  std::string s;
  for (int i = 1; i < kNumSemanticClasses; ++i) {
    if (!s.empty()) s += ", ";
    s += semanticClassName(static_cast<SemanticClass>(i));
  }
  return s;
}

std::string directoryOf(const std::string& path) {
  size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string stemOf(const std::string& path) {
  size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  size_t dot = base.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

// Context handed to tinygltf's image callback: the model being filled, to bound-check image
// buffer views (tinygltf does not).
struct ImageLoadContext {
  const tinygltf::Model* model = nullptr;
};

// Keeps the encoded bytes of every image (decoded later, only for images a material uses, so
// that errors can name the material). Rejects an image buffer view outside its buffer.
bool keepEncodedImage(tinygltf::Image* image, const int image_idx, std::string* err,
                      std::string* /*warn*/, int /*req_width*/, int /*req_height*/,
                      const unsigned char* bytes, int size, void* user_data) {
  const auto* ctx = static_cast<const ImageLoadContext*>(user_data);
  if (image->bufferView >= 0) {
    const tinygltf::Model& m = *ctx->model;
    bool ok = false;
    if (static_cast<size_t>(image->bufferView) < m.bufferViews.size()) {
      const tinygltf::BufferView& bv = m.bufferViews[static_cast<size_t>(image->bufferView)];
      if (bv.buffer >= 0 && static_cast<size_t>(bv.buffer) < m.buffers.size()) {
        size_t n = m.buffers[static_cast<size_t>(bv.buffer)].data.size();
        ok = bv.byteOffset <= n && bv.byteLength <= n - bv.byteOffset &&
             bv.byteLength <= static_cast<size_t>(std::numeric_limits<int>::max()) &&
             static_cast<size_t>(size) == bv.byteLength;
      }
    }
    if (!ok) {
      if (err)
        *err += "image[" + std::to_string(image_idx) + "] bufferView " +
                std::to_string(image->bufferView) + " lies outside its buffer\n";
      return false;
    }
  }
  if (size <= 0 || bytes == nullptr) {
    if (err) *err += "image[" + std::to_string(image_idx) + "] has no data\n";
    return false;
  }
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  image->width = image->height = image->component = image->bits = -1;
  return true;
}

// A validated view of an accessor's elements.
struct AccessorView {
  const uint8_t* data = nullptr;
  size_t count = 0;
  size_t stride = 0;
  int component_type = 0;
  int components = 0;
  bool normalized = false;
};

int componentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

int typeComponents(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return 1;
    case TINYGLTF_TYPE_VEC2:
      return 2;
    case TINYGLTF_TYPE_VEC3:
      return 3;
    case TINYGLTF_TYPE_VEC4:
      return 4;
    case TINYGLTF_TYPE_MAT2:
      return 4;
    case TINYGLTF_TYPE_MAT3:
      return 9;
    case TINYGLTF_TYPE_MAT4:
      return 16;
    default:
      return 0;
  }
}

float readComponent(const uint8_t* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? static_cast<float>(p[0]) / 255.0f : static_cast<float>(p[0]);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? static_cast<float>(v) / 65535.0f : static_cast<float>(v);
    }
    default:
      return 0.0f;
  }
}

// tinygltf's file callbacks, refusing any file outside the scene's folder (and remembering it).
struct FolderGuard {
  std::string folder;
  std::string escaped;  // the first file asked for outside the folder
};

bool guardedFileExists(const std::string& abs_filename, void* user_data) {
  auto* g = static_cast<FolderGuard*>(user_data);
  const bool exists = tinygltf::FileExists(abs_filename, nullptr);
  if (!isInsideFolder(abs_filename, g->folder)) {
    // tinygltf probes several folders: only a file that is there outside would have been read.
    if (exists && g->escaped.empty()) g->escaped = abs_filename;
    return false;
  }
  return exists;
}

bool guardedReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& filepath,
                          void* user_data) {
  auto* g = static_cast<FolderGuard*>(user_data);
  if (!isInsideFolder(filepath, g->folder)) {
    if (g->escaped.empty()) g->escaped = filepath;
    if (err) *err += "refused a file outside the scene's folder: " + filepath + "\n";
    return false;
  }
  return tinygltf::ReadWholeFile(out, err, filepath, nullptr);
}

class Loader {
 public:
  explicit Loader(std::string path) : path_(std::move(path)) {}

  Scene load() {
    parse();
    checkExtensions();
    readSceneExtras();
    readMaterials();
    walkNodes();
    if (scene_.triangleCount() == 0)
      fail("scene", "at least one triangle in the default scene", "none");
    return std::move(scene_);
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& expected,
                         const std::string& found = {}) const {
    throw InputError(path_, field, expected, found);
  }

  // ---- file -------------------------------------------------------------------------------

  void parse() {
    std::ifstream in(path_, std::ios::binary);
    if (!in) fail("", "a readable glTF (.gltf or .glb) file", "cannot open it");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    if (in.bad()) fail("", "a readable glTF file", "a read error");
    if (bytes.empty()) fail("", "a glTF 2.0 file", "an empty file");
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
      fail("", "a glTF file under 4 GiB", std::to_string(bytes.size()) + " bytes");

    tinygltf::TinyGLTF gltf;
    // Every file the scene names is read from inside its folder (vilivo/core/path_policy.h).
    const std::string dir = directoryOf(path_);
    FolderGuard guard{dir, {}};
    tinygltf::FsCallbacks fs_callbacks;
    fs_callbacks.FileExists = &guardedFileExists;
    fs_callbacks.ExpandFilePath = &tinygltf::ExpandFilePath;
    fs_callbacks.ReadWholeFile = &guardedReadWholeFile;
    fs_callbacks.WriteWholeFile = &tinygltf::WriteWholeFile;
    fs_callbacks.user_data = &guard;
    gltf.SetFsCallbacks(fs_callbacks);
    ImageLoadContext ctx;
    ctx.model = &model_;
    gltf.SetImageLoader(&keepEncodedImage, &ctx);
    std::string err, warn;
    bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    bool ok;
    if (binary) {
      ok = gltf.LoadBinaryFromMemory(&model_, &err, &warn, bytes.data(),
                                     static_cast<unsigned int>(bytes.size()), dir);
    } else {
      ok = gltf.LoadASCIIFromString(&model_, &err, &warn,
                                    reinterpret_cast<const char*>(bytes.data()),
                                    static_cast<unsigned int>(bytes.size()), dir);
    }
    if (!guard.escaped.empty())
      fail("uri", "a file inside the scene's folder " + quoted(dir) + " (no '..', absolute paths or links out)",
           quoted(guard.escaped));
    if (!ok) {
      while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
      for (char& c : err)
        if (c == '\n') c = ';';
      fail(binary ? "glb" : "json", "a valid glTF 2.0 file", "tinygltf: " + err);
    }
    warn_ = warn;
    // glTF 1.0 files parse far enough to look empty or wrong; a 2.x minor version reads as 2.0.
    const std::string& v = model_.asset.version;
    if (v.size() < 2 || v[0] != '2' || v[1] != '.') fail("asset.version", "2.0 (glTF 2)", quoted(v));
  }

  void checkExtensions() const {
    for (const std::string& ext : model_.extensionsRequired) {
      bool known = false;
      for (const char* s : kSupportedExtensions) known = known || ext == s;
      if (!known)
        fail("extensionsRequired", "only supported extensions (KHR_lights_punctual, "
                                   "KHR_materials_emissive_strength)",
             quoted(ext));
    }
  }

  // ---- extras -----------------------------------------------------------------------------

  std::optional<SemanticClass> classFromExtras(const tinygltf::Value& extras,
                                               const std::string& where) const {
    if (!extras.IsObject() || !extras.Has("vilivo_class")) return std::nullopt;
    const tinygltf::Value& v = extras.Get("vilivo_class");
    if (!v.IsString()) fail(where + ": extras.vilivo_class", "a class name string");
    auto c = semanticClassFromName(v.Get<std::string>());
    if (!c) fail(where + ": extras.vilivo_class", "one of " + validClassNames(),
                 quoted(v.Get<std::string>()));
    return c;
  }

  Eigen::Vector3f readRgb(const tinygltf::Value& v, const std::string& field) const {
    if (!v.IsArray() || v.ArrayLen() != 3)
      fail(field, "an array of 3 numbers [r, g, b]");
    Eigen::Vector3f out;
    for (int i = 0; i < 3; ++i) {
      const tinygltf::Value& x = v.Get(i);
      if (!x.IsNumber()) fail(field, "an array of 3 numbers [r, g, b]");
      double d = x.GetNumberAsDouble();
      if (!std::isfinite(d) || d < 0) fail(field, "finite non-negative numbers", std::to_string(d));
      out[i] = static_cast<float>(d);
    }
    return out;
  }

  void readVilivoExtras(const tinygltf::Value& extras, const std::string& where) {
    if (!extras.IsObject() || !extras.Has("vilivo")) return;
    const tinygltf::Value& v = extras.Get("vilivo");
    const std::string f = where + ".extras.vilivo";
    if (!v.IsObject()) fail(f, "an object");
    for (const std::string& key : v.Keys()) {
      const tinygltf::Value& x = v.Get(key);
      if (key == "default_class") {
        if (!x.IsString()) fail(f + ".default_class", "a class name string");
        auto c = semanticClassFromName(x.Get<std::string>());
        if (!c) fail(f + ".default_class", "one of " + validClassNames(),
                     quoted(x.Get<std::string>()));
        default_class_ = c;
      } else if (key == "sky_zenith") {
        scene_.sky_zenith = readRgb(x, f + ".sky_zenith");
      } else if (key == "sky_horizon") {
        scene_.sky_horizon = readRgb(x, f + ".sky_horizon");
      } else if (key == "ambient") {
        scene_.ambient = readRgb(x, f + ".ambient");
      } else {
        fail(f, "only the keys default_class, sky_zenith, sky_horizon, ambient", quoted(key));
      }
    }
  }

  int defaultSceneIndex() const {
    if (model_.scenes.empty() && model_.defaultScene >= 0)
      fail("scene", "an index into scenes (none)", std::to_string(model_.defaultScene));
    if (model_.scenes.empty()) return -1;
    if (model_.defaultScene < 0) return 0;
    if (static_cast<size_t>(model_.defaultScene) >= model_.scenes.size())
      fail("scene", "an index into scenes (" + std::to_string(model_.scenes.size()) + ")",
           std::to_string(model_.defaultScene));
    return model_.defaultScene;
  }

  void readSceneExtras() {
    // The asset's extras first, then the scene's, which win key by key.
    readVilivoExtras(model_.asset.extras, "asset");
    int s = defaultSceneIndex();
    if (s >= 0) {
      const tinygltf::Scene& sc = model_.scenes[static_cast<size_t>(s)];
      readVilivoExtras(sc.extras, "scenes[" + std::to_string(s) + "]");
      scene_.name = sc.name;
    }
    if (scene_.name.empty()) scene_.name = stemOf(path_);
  }

  // ---- materials and textures ------------------------------------------------------------

  static std::string materialLabel(const tinygltf::Material& m, size_t i) {
    return "material " + quoted(m.name) + " (materials[" + std::to_string(i) + "])";
  }

  static WrapMode wrapMode(int w, bool* ok) {
    *ok = true;
    switch (w) {
      case TINYGLTF_TEXTURE_WRAP_REPEAT:
        return WrapMode::kRepeat;
      case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
        return WrapMode::kClampToEdge;
      case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
        return WrapMode::kMirroredRepeat;
      default:
        *ok = false;
        return WrapMode::kRepeat;
    }
  }

  void readMaterials() {
    // Which images the materials use, in image order: the Scene's textures.
    std::vector<int> texture_of_image(model_.images.size(), -1);
    struct Pending {
      int image;
      WrapMode s, t;
    };
    std::vector<std::optional<Pending>> pending(model_.materials.size());
    for (size_t i = 0; i < model_.materials.size(); ++i) {
      const tinygltf::Material& gm = model_.materials[i];
      const std::string label = materialLabel(gm, i);
      const tinygltf::TextureInfo& ti = gm.pbrMetallicRoughness.baseColorTexture;
      if (ti.index < 0) continue;
      if (static_cast<size_t>(ti.index) >= model_.textures.size())
        fail(label + ": baseColorTexture.index",
             "an index into textures (" + std::to_string(model_.textures.size()) + ")",
             std::to_string(ti.index));
      if (ti.texCoord != 0)
        fail(label + ": baseColorTexture.texCoord", "0 (only TEXCOORD_0 is supported)",
             std::to_string(ti.texCoord));
      const tinygltf::Texture& tex = model_.textures[static_cast<size_t>(ti.index)];
      const std::string tlabel = label + ": textures[" + std::to_string(ti.index) + "]";
      if (tex.source < 0 || static_cast<size_t>(tex.source) >= model_.images.size())
        fail(tlabel + ".source",
             "an index into images (" + std::to_string(model_.images.size()) + ")",
             std::to_string(tex.source));
      Pending p{tex.source, WrapMode::kRepeat, WrapMode::kRepeat};
      if (tex.sampler >= 0) {
        if (static_cast<size_t>(tex.sampler) >= model_.samplers.size())
          fail(tlabel + ".sampler",
               "an index into samplers (" + std::to_string(model_.samplers.size()) + ")",
               std::to_string(tex.sampler));
        const tinygltf::Sampler& smp = model_.samplers[static_cast<size_t>(tex.sampler)];
        bool ok_s, ok_t;
        p.s = wrapMode(smp.wrapS, &ok_s);
        p.t = wrapMode(smp.wrapT, &ok_t);
        if (!ok_s || !ok_t)
          fail(tlabel + ": samplers[" + std::to_string(tex.sampler) + "].wrapS/wrapT",
               "10497 (REPEAT), 33071 (CLAMP_TO_EDGE) or 33648 (MIRRORED_REPEAT)",
               std::to_string(ok_s ? smp.wrapT : smp.wrapS));
      }
      pending[i] = p;
      texture_of_image[static_cast<size_t>(tex.source)] = 0;
    }
    // Decode the used images in image order; the first material using each names it in errors.
    for (size_t img = 0; img < model_.images.size(); ++img) {
      if (texture_of_image[img] < 0) continue;
      std::string user;
      for (size_t i = 0; i < pending.size() && user.empty(); ++i)
        if (pending[i] && pending[i]->image == static_cast<int>(img))
          user = materialLabel(model_.materials[i], i);
      texture_of_image[img] = static_cast<int>(scene_.textures.size());
      scene_.textures.push_back(decodeImage(img, user));
    }

    for (size_t i = 0; i < model_.materials.size(); ++i) {
      const tinygltf::Material& gm = model_.materials[i];
      const std::string label = materialLabel(gm, i);
      Material m;
      m.name = gm.name;
      const std::vector<double>& bc = gm.pbrMetallicRoughness.baseColorFactor;
      if (bc.size() != 4 && bc.size() != 3)
        fail(label + ": pbrMetallicRoughness.baseColorFactor", "4 numbers",
             std::to_string(bc.size()));
      for (int k = 0; k < 3; ++k) {
        double c = bc[static_cast<size_t>(k)];
        if (!std::isfinite(c) || c < 0)
          fail(label + ": pbrMetallicRoughness.baseColorFactor", "finite numbers >= 0",
               std::to_string(c));
        m.base_colour[k] = static_cast<float>(c);
      }
      const double roughness = gm.pbrMetallicRoughness.roughnessFactor;
      if (!std::isfinite(roughness) || roughness < 0 || roughness > 1)
        fail(label + ": pbrMetallicRoughness.roughnessFactor", "a number from 0 to 1",
             std::to_string(roughness));
      m.roughness = static_cast<float>(roughness);
      if (pending[i]) {
        m.base_colour_texture = texture_of_image[static_cast<size_t>(pending[i]->image)];
        m.wrap_s = pending[i]->s;
        m.wrap_t = pending[i]->t;
      }
      std::array<double, 3> e{0, 0, 0};
      if (!gm.emissiveFactor.empty()) {
        if (gm.emissiveFactor.size() != 3)
          fail(label + ": emissiveFactor", "3 numbers", std::to_string(gm.emissiveFactor.size()));
        for (size_t k = 0; k < 3; ++k) e[k] = gm.emissiveFactor[k];
      }
      double strength = 1.0;
      auto it = gm.extensions.find("KHR_materials_emissive_strength");
      if (it != gm.extensions.end() && it->second.IsObject() &&
          it->second.Has("emissiveStrength")) {
        const tinygltf::Value& v = it->second.Get("emissiveStrength");
        if (!v.IsNumber())
          fail(label + ": KHR_materials_emissive_strength.emissiveStrength", "a number");
        strength = v.GetNumberAsDouble();
      }
      for (size_t k = 0; k < 3; ++k)
        if (!std::isfinite(e[k]) || e[k] < 0)
          fail(label + ": emissiveFactor", "finite numbers >= 0", std::to_string(e[k]));
      if (!std::isfinite(strength) || strength < 0)
        fail(label + ": KHR_materials_emissive_strength.emissiveStrength",
             "a finite number >= 0", std::to_string(strength));
      m.emissive = gc::combineColour(e, strength);
      if (!m.emissive.allFinite())
        fail(label + ": emissive", "a finite emissive radiance");
      scene_.materials.push_back(std::move(m));
    }
  }

  TextureImage decodeImage(size_t index, const std::string& user) {
    const tinygltf::Image& gi = model_.images[index];
    std::string label = "image " + quoted(gi.name.empty() ? gi.uri : gi.name) + " (images[" +
                        std::to_string(index) + "]";
    if (!gi.uri.empty() && !gi.name.empty() && gi.uri.rfind("data:", 0) != 0)
      label += ", " + quoted(gi.uri);
    label += ")";
    if (!user.empty()) label += " used by " + user;
    if (gi.image.empty()) {
      std::string why = "no data";
      if (!gi.uri.empty() && gi.uri.rfind("data:", 0) != 0)
        why = "the file " + quoted(gi.uri) + " is missing or unreadable";
      fail(label, "an image file that can be read", why);
    }
    if (!gi.as_is)
      fail(label, "encoded image data");  // cannot happen with keepEncodedImage
    if (gi.image.size() > static_cast<size_t>(std::numeric_limits<int>::max()))
      fail(label, "an image under 2 GiB");
    const int n = static_cast<int>(gi.image.size());
    int w = 0, h = 0, comp = 0;
    if (!stbi_info_from_memory(gi.image.data(), n, &w, &h, &comp))
      fail(label, "a PNG or JPEG image",
           std::string("undecodable data (") + (stbi_failure_reason() ? stbi_failure_reason() : "?") +
               ")");
    if (w < 1 || h < 1 || w > kMaxTextureSide || h > kMaxTextureSide ||
        static_cast<uint64_t>(w) * static_cast<uint64_t>(h) > kMaxTexturePixels)
      fail(label, "an image of at most 8192 x 8192 pixels (32768 on a side)",
           std::to_string(w) + " x " + std::to_string(h));
    // 16-bit images come back as 8 bits (stb keeps the high byte).
    unsigned char* data = stbi_load_from_memory(gi.image.data(), n, &w, &h, &comp, 0);
    if (data == nullptr || w < 1 || h < 1 || comp < 1 || comp > 4) {
      if (data) stbi_image_free(data);
      fail(label, "a PNG or JPEG image",
           std::string("undecodable data (") + (stbi_failure_reason() ? stbi_failure_reason() : "?") +
               ")");
    }
    TextureImage t;
    t.name = gi.name.empty() ? gi.uri : gi.name;
    if (t.name.rfind("data:", 0) == 0) t.name = "images[" + std::to_string(index) + "]";
    t.width = w;
    t.height = h;
    t.channels = comp == 1 || comp == 3 ? 3 : 4;
    const size_t pixels = static_cast<size_t>(w) * static_cast<size_t>(h);
    t.pixels.resize(pixels * static_cast<size_t>(t.channels));
    if (comp == t.channels) {
      std::memcpy(t.pixels.data(), data, t.pixels.size());
    } else {  // grey -> RGB, grey + alpha -> RGBA
      for (size_t p = 0; p < pixels; ++p) {
        const unsigned char* s = data + p * static_cast<size_t>(comp);
        uint8_t* d = t.pixels.data() + p * static_cast<size_t>(t.channels);
        d[0] = d[1] = d[2] = s[0];
        if (t.channels == 4) d[3] = s[1];
      }
    }
    stbi_image_free(data);
    return t;
  }

  // ---- nodes ------------------------------------------------------------------------------

  std::string nodeLabel(int i) const {
    return "node " + quoted(model_.nodes[static_cast<size_t>(i)].name) + " (nodes[" +
           std::to_string(i) + "])";
  }

  Eigen::Matrix4d localMatrix(int index) const {
    const tinygltf::Node& n = model_.nodes[static_cast<size_t>(index)];
    const std::string label = nodeLabel(index);
    auto finite = [&](const std::vector<double>& v, const char* field) {
      for (double x : v)
        if (!std::isfinite(x)) fail(label + ": " + field, "finite numbers");
    };
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16)
        fail(label + ": matrix", "16 numbers", std::to_string(n.matrix.size()));
      finite(n.matrix, "matrix");
      Eigen::Matrix4d m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[static_cast<size_t>(c * 4 + r)];
      if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
        fail(label + ": matrix", "an affine matrix (last row 0 0 0 1)");
      return m;
    }
    Eigen::Vector3d t = Eigen::Vector3d::Zero(), s = Eigen::Vector3d::Ones();
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (!n.translation.empty()) {
      if (n.translation.size() != 3)
        fail(label + ": translation", "3 numbers", std::to_string(n.translation.size()));
      finite(n.translation, "translation");
      t = Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]);
    }
    if (!n.rotation.empty()) {
      if (n.rotation.size() != 4)
        fail(label + ": rotation", "4 numbers (a quaternion x, y, z, w)",
             std::to_string(n.rotation.size()));
      finite(n.rotation, "rotation");
      q = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
      double norm = q.norm();
      if (!(norm > 1e-9) || !std::isfinite(norm)) fail(label + ": rotation", "a unit quaternion");
      q.normalize();
    }
    if (!n.scale.empty()) {
      if (n.scale.size() != 3) fail(label + ": scale", "3 numbers", std::to_string(n.scale.size()));
      finite(n.scale, "scale");
      s = Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]);
    }
    return gc::trsMatrix(t, q, s);
  }

  void walkNodes() {
    const size_t num_nodes = model_.nodes.size();
    std::vector<int> roots;
    int s = defaultSceneIndex();
    if (s >= 0) {
      roots = model_.scenes[static_cast<size_t>(s)].nodes;
    } else {  // no scenes: every node without a parent is a root
      std::vector<char> is_child(num_nodes, 0);
      for (const tinygltf::Node& n : model_.nodes)
        for (int c : n.children)
          if (c >= 0 && static_cast<size_t>(c) < num_nodes) is_child[static_cast<size_t>(c)] = 1;
      for (size_t i = 0; i < num_nodes; ++i)
        if (!is_child[i]) roots.push_back(static_cast<int>(i));
    }

    struct Item {
      int node;
      Eigen::Matrix4d parent;
      std::optional<SemanticClass> cls;
    };
    std::vector<char> visited(num_nodes, 0);
    std::vector<Item> stack;
    // Depth first, children in order: push in reverse.
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
      stack.push_back({*it, Eigen::Matrix4d::Identity(), std::nullopt});
    while (!stack.empty()) {
      Item item = std::move(stack.back());
      stack.pop_back();
      if (item.node < 0 || static_cast<size_t>(item.node) >= num_nodes)
        fail("scene nodes / children", "indices into nodes (" + std::to_string(num_nodes) + ")",
             std::to_string(item.node));
      const size_t ni = static_cast<size_t>(item.node);
      if (visited[ni])
        fail(nodeLabel(item.node), "a node tree (each node with at most one parent, no cycles)",
             "the node reached twice");
      visited[ni] = 1;
      const tinygltf::Node& node = model_.nodes[ni];
      Eigen::Matrix4d world = item.parent * localMatrix(item.node);
      if (!world.allFinite()) fail(nodeLabel(item.node), "a finite world transform");
      std::optional<SemanticClass> cls = classFromExtras(node.extras, nodeLabel(item.node));
      if (!cls) cls = item.cls;

      if (node.mesh >= 0) addMesh(item.node, world, cls);
      else if (node.mesh < -1) fail(nodeLabel(item.node) + ": mesh", "an index into meshes");
      addLight(item.node, world);

      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
        stack.push_back({*it, world, cls});
    }
  }

  void addLight(int node_index, const Eigen::Matrix4d& world) {
    const tinygltf::Node& node = model_.nodes[static_cast<size_t>(node_index)];
    auto it = node.extensions.find("KHR_lights_punctual");
    if (it == node.extensions.end()) return;
    const std::string label = nodeLabel(node_index) + ": extensions.KHR_lights_punctual";
    if (!it->second.IsObject() || !it->second.Has("light") || !it->second.Get("light").IsInt())
      fail(label, "an object {\"light\": index}");
    int li = it->second.Get("light").Get<int>();
    if (li < 0 || static_cast<size_t>(li) >= model_.lights.size())
      fail(label + ".light", "an index into lights (" + std::to_string(model_.lights.size()) + ")",
           std::to_string(li));
    const tinygltf::Light& l = model_.lights[static_cast<size_t>(li)];
    const std::string llabel = "light " + quoted(l.name) + " (KHR_lights_punctual.lights[" +
                               std::to_string(li) + "]) at " + nodeLabel(node_index);
    std::array<double, 3> colour{1, 1, 1};
    if (!l.color.empty()) {
      if (l.color.size() != 3) fail(llabel + ": color", "3 numbers");
      for (size_t k = 0; k < 3; ++k) colour[k] = l.color[k];
    }
    for (double c : colour)
      if (!std::isfinite(c) || c < 0) fail(llabel + ": color", "finite numbers >= 0");
    if (!std::isfinite(l.intensity) || l.intensity < 0)
      fail(llabel + ": intensity", "a finite number >= 0", std::to_string(l.intensity));
    Eigen::Vector3f value = gc::combineColour(colour, l.intensity);
    if (!value.allFinite()) fail(llabel, "a finite colour * intensity");
    if (l.type == "directional") {
      DirectionalLight sun;
      if (!gc::directionToLight(world, &sun.direction_to_light))
        fail(llabel, "a node transform that keeps the light's direction");
      sun.irradiance = value;
      scene_.suns.push_back(sun);
    } else if (l.type == "point") {
      if (!std::isfinite(l.range) || l.range < 0)
        fail(llabel + ": range", "a finite number >= 0 (0: unlimited)", std::to_string(l.range));
      PointLight lamp;
      lamp.position = world.block<3, 1>(0, 3).cast<float>();
      lamp.intensity = value;
      lamp.range = static_cast<float>(l.range);
      scene_.lamps.push_back(lamp);
    } else {
      fail(llabel + ": type", "directional or point (spot lights are not supported)",
           quoted(l.type));
    }
  }

  AccessorView accessor(int index, const std::string& label, bool allow_normalized_ints,
                        int want_components) const {
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
      fail(label, "an index into accessors (" + std::to_string(model_.accessors.size()) + ")",
           std::to_string(index));
    const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
    const std::string al = label + " (accessors[" + std::to_string(index) + "])";
    if (a.sparse.isSparse) fail(al, "a non-sparse accessor", "a sparse one");
    if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= model_.bufferViews.size())
      fail(al + ".bufferView",
           "an index into bufferViews (" + std::to_string(model_.bufferViews.size()) + ")",
           std::to_string(a.bufferView));
    const tinygltf::BufferView& bv = model_.bufferViews[static_cast<size_t>(a.bufferView)];
    const std::string bl = al + ": bufferViews[" + std::to_string(a.bufferView) + "]";
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model_.buffers.size())
      fail(bl + ".buffer", "an index into buffers (" + std::to_string(model_.buffers.size()) + ")",
           std::to_string(bv.buffer));
    const tinygltf::Buffer& buf = model_.buffers[static_cast<size_t>(bv.buffer)];
    const size_t buf_size = buf.data.size();
    if (bv.byteOffset > buf_size || bv.byteLength > buf_size - bv.byteOffset)
      fail(bl, "a byte range inside buffers[" + std::to_string(bv.buffer) + "] (" +
                   std::to_string(buf_size) + " bytes)",
           "offset " + std::to_string(bv.byteOffset) + " length " + std::to_string(bv.byteLength));
    const int csize = componentSize(a.componentType);
    const int ncomp = typeComponents(a.type);
    if (csize == 0 || ncomp == 0) fail(al, "a valid componentType and type");
    if (ncomp != want_components)
      fail(al + ".type", std::to_string(want_components) + " components", std::to_string(ncomp));
    const bool is_float = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool is_unorm = (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                           a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) &&
                          a.normalized;
    if (!(is_float || (allow_normalized_ints && is_unorm)))
      fail(al + ".componentType",
           allow_normalized_ints ? "FLOAT, or normalized UNSIGNED_BYTE / UNSIGNED_SHORT"
                                 : "FLOAT",
           std::to_string(a.componentType) + (a.normalized ? " (normalized)" : ""));
    AccessorView v;
    v.component_type = a.componentType;
    v.components = ncomp;
    v.normalized = a.normalized;
    v.count = a.count;
    const size_t elem = static_cast<size_t>(csize) * static_cast<size_t>(ncomp);
    v.stride = bv.byteStride ? bv.byteStride : elem;
    if (v.stride < elem) fail(bl + ".byteStride", ">= " + std::to_string(elem), std::to_string(v.stride));
    checkRange(a, bv, elem, v.stride, al);
    v.data = buf.data.data() + bv.byteOffset + a.byteOffset;
    return v;
  }

  void checkRange(const tinygltf::Accessor& a, const tinygltf::BufferView& bv, size_t elem,
                  size_t stride, const std::string& al) const {
    if (a.count == 0) return;
    // byteOffset + (count - 1) * stride + elem <= byteLength, without overflow.
    bool ok = a.byteOffset <= bv.byteLength && elem <= bv.byteLength - a.byteOffset;
    if (ok) {
      size_t room = bv.byteLength - a.byteOffset - elem;
      ok = (a.count - 1) <= room / stride;
    }
    if (!ok)
      fail(al, "count * stride inside its bufferView (" + std::to_string(bv.byteLength) +
                   " bytes)",
           "byteOffset " + std::to_string(a.byteOffset) + ", count " + std::to_string(a.count) +
               ", stride " + std::to_string(stride));
  }

  std::vector<uint32_t> readIndices(int index, size_t num_vertices,
                                    const std::string& label) const {
    if (index < 0 || static_cast<size_t>(index) >= model_.accessors.size())
      fail(label + ": indices",
           "an index into accessors (" + std::to_string(model_.accessors.size()) + ")",
           std::to_string(index));
    const tinygltf::Accessor& a = model_.accessors[static_cast<size_t>(index)];
    const std::string al = label + ": indices (accessors[" + std::to_string(index) + "])";
    if (a.sparse.isSparse) fail(al, "a non-sparse accessor", "a sparse one");
    if (a.type != TINYGLTF_TYPE_SCALAR) fail(al + ".type", "SCALAR");
    int csize = 0;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        csize = 1;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        csize = 2;
        break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        csize = 4;
        break;
      default:
        fail(al + ".componentType", "UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
             std::to_string(a.componentType));
    }
    if (a.bufferView < 0 || static_cast<size_t>(a.bufferView) >= model_.bufferViews.size())
      fail(al + ".bufferView",
           "an index into bufferViews (" + std::to_string(model_.bufferViews.size()) + ")",
           std::to_string(a.bufferView));
    const tinygltf::BufferView& bv = model_.bufferViews[static_cast<size_t>(a.bufferView)];
    const std::string bl = al + ": bufferViews[" + std::to_string(a.bufferView) + "]";
    if (bv.buffer < 0 || static_cast<size_t>(bv.buffer) >= model_.buffers.size())
      fail(bl + ".buffer", "an index into buffers", std::to_string(bv.buffer));
    const tinygltf::Buffer& buf = model_.buffers[static_cast<size_t>(bv.buffer)];
    if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
      fail(bl, "a byte range inside its buffer");
    const size_t elem = static_cast<size_t>(csize);
    const size_t stride = bv.byteStride ? bv.byteStride : elem;
    checkRange(a, bv, elem, stride, al);
    const uint8_t* p = buf.data.data() + bv.byteOffset + a.byteOffset;
    std::vector<uint32_t> out(a.count);
    for (size_t i = 0; i < a.count; ++i, p += stride) {
      uint32_t v;
      if (csize == 1) {
        v = p[0];
      } else if (csize == 2) {
        uint16_t s;
        std::memcpy(&s, p, 2);
        v = s;
      } else {
        std::memcpy(&v, p, 4);
      }
      if (v >= num_vertices)
        fail(al, "indices < the vertex count " + std::to_string(num_vertices),
             std::to_string(v) + " at position " + std::to_string(i));
      out[i] = v;
    }
    return out;
  }

  void addMesh(int node_index, const Eigen::Matrix4d& world,
               const std::optional<SemanticClass>& node_class) {
    const tinygltf::Node& node = model_.nodes[static_cast<size_t>(node_index)];
    if (static_cast<size_t>(node.mesh) >= model_.meshes.size())
      fail(nodeLabel(node_index) + ": mesh",
           "an index into meshes (" + std::to_string(model_.meshes.size()) + ")",
           std::to_string(node.mesh));
    const tinygltf::Mesh& gmesh = model_.meshes[static_cast<size_t>(node.mesh)];
    const std::string mlabel = nodeLabel(node_index) + ", mesh " + quoted(gmesh.name) +
                               " (meshes[" + std::to_string(node.mesh) + "])";
    const std::optional<SemanticClass> mesh_class = classFromExtras(gmesh.extras, mlabel);

    const Eigen::Matrix3d lin = world.block<3, 3>(0, 0);
    const Eigen::Vector3d trans = world.block<3, 1>(0, 3);
    const bool identity = world.isIdentity(0.0);
    const double det = lin.determinant();
    if (!std::isfinite(det) || std::abs(det) < 1e-300)
      fail(nodeLabel(node_index), "a non-singular world transform for a mesh");
    const Eigen::Matrix3d normal_matrix = lin.inverse().transpose();
    const bool flip = det < 0;

    for (size_t pi = 0; pi < gmesh.primitives.size(); ++pi) {
      const tinygltf::Primitive& prim = gmesh.primitives[pi];
      const std::string plabel = mlabel + ", primitive " + std::to_string(pi);
      int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN)
        fail(plabel + ": mode", "4 (TRIANGLES), 5 (TRIANGLE_STRIP) or 6 (TRIANGLE_FAN)",
             std::to_string(mode));

      Mesh mesh;
      mesh.name = (node.name.empty() ? "nodes[" + std::to_string(node_index) + "]" : node.name) +
                  "/" + (gmesh.name.empty() ? "meshes[" + std::to_string(node.mesh) + "]" : gmesh.name) +
                  "/" + std::to_string(pi);

      // Material and class.
      std::optional<SemanticClass> material_class;
      if (prim.material >= 0) {
        if (static_cast<size_t>(prim.material) >= model_.materials.size())
          fail(plabel + ": material",
               "an index into materials (" + std::to_string(model_.materials.size()) + ")",
               std::to_string(prim.material));
        mesh.material = prim.material;
        const tinygltf::Material& gm = model_.materials[static_cast<size_t>(prim.material)];
        material_class =
            classFromExtras(gm.extras, materialLabel(gm, static_cast<size_t>(prim.material)));
      } else if (prim.material < -1) {
        fail(plabel + ": material", "an index into materials", std::to_string(prim.material));
      }
      std::optional<SemanticClass> cls = node_class;
      if (!cls) cls = mesh_class;
      if (!cls) cls = material_class;
      if (!cls) cls = default_class_;
      if (!cls)
        fail(plabel, "a semantic class: extras.vilivo_class on the node (or a parent), the mesh "
                     "or the material, or extras.vilivo.default_class on the scene",
             "none");
      mesh.semantic_class = *cls;

      // Attributes.
      auto pos_it = prim.attributes.find("POSITION");
      if (pos_it == prim.attributes.end()) fail(plabel, "a POSITION attribute", "none");
      AccessorView pos = accessor(pos_it->second, plabel + ": POSITION", false, 3);
      const size_t nv = pos.count;
      mesh.positions.resize(nv);
      const uint8_t* p = pos.data;
      for (size_t i = 0; i < nv; ++i, p += pos.stride) {
        float xyz[3];
        std::memcpy(xyz, p, 12);
        if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
          fail(plabel + ": POSITION", "finite coordinates", "NaN or infinity at vertex " +
                                                                 std::to_string(i));
        Eigen::Vector3f v(xyz[0], xyz[1], xyz[2]);
        if (!identity) {
          v = (lin * v.cast<double>() + trans).cast<float>();
          if (!v.allFinite())
            fail(plabel + ": POSITION", "finite world coordinates",
                 "overflow at vertex " + std::to_string(i));
        }
        mesh.positions[i] = v;
      }

      auto nrm_it = prim.attributes.find("NORMAL");
      if (nrm_it != prim.attributes.end()) {
        AccessorView nrm = accessor(nrm_it->second, plabel + ": NORMAL", false, 3);
        if (nrm.count != nv)
          fail(plabel + ": NORMAL", "as many normals as positions (" + std::to_string(nv) + ")",
               std::to_string(nrm.count));
        mesh.normals.resize(nv);
        bool degenerate = false;
        const uint8_t* q = nrm.data;
        for (size_t i = 0; i < nv; ++i, q += nrm.stride) {
          float xyz[3];
          std::memcpy(xyz, q, 12);
          Eigen::Vector3d n(xyz[0], xyz[1], xyz[2]);
          if (!n.allFinite())
            fail(plabel + ": NORMAL", "finite normals", "NaN or infinity at vertex " +
                                                            std::to_string(i));
          if (!identity) n = normal_matrix * n;
          if (!gc::unitNormal(n, &mesh.normals[i])) {
            degenerate = true;
            break;
          }
        }
        if (degenerate) mesh.normals.clear();  // a zero normal: flat shading for this mesh
      }

      auto uv_it = prim.attributes.find("TEXCOORD_0");
      if (uv_it != prim.attributes.end()) {
        AccessorView uv = accessor(uv_it->second, plabel + ": TEXCOORD_0", true, 2);
        if (uv.count != nv)
          fail(plabel + ": TEXCOORD_0",
               "as many coordinates as positions (" + std::to_string(nv) + ")",
               std::to_string(uv.count));
        mesh.uvs.resize(nv);
        const int cs = componentSize(uv.component_type);
        const uint8_t* q = uv.data;
        for (size_t i = 0; i < nv; ++i, q += uv.stride) {
          float u = readComponent(q, uv.component_type, uv.normalized);
          float w = readComponent(q + cs, uv.component_type, uv.normalized);
          if (!std::isfinite(u) || !std::isfinite(w))
            fail(plabel + ": TEXCOORD_0", "finite coordinates",
                 "NaN or infinity at vertex " + std::to_string(i));
          mesh.uvs[i] = Eigen::Vector2f(u, w);
        }
      }

      // Triangles.
      std::vector<uint32_t> idx;
      if (prim.indices >= 0) {
        idx = readIndices(prim.indices, nv, plabel);
      } else if (prim.indices < -1) {
        fail(plabel + ": indices", "an index into accessors", std::to_string(prim.indices));
      } else {
        if (nv > std::numeric_limits<uint32_t>::max()) fail(plabel, "fewer than 2^32 vertices");
        idx.resize(nv);
        for (size_t i = 0; i < nv; ++i) idx[i] = static_cast<uint32_t>(i);
      }
      if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (idx.size() % 3 != 0)
          fail(plabel, "a multiple of 3 vertices or indices for TRIANGLES",
               std::to_string(idx.size()));
        mesh.indices = std::move(idx);
      } else if (idx.size() >= 3) {
        const size_t nt = idx.size() - 2;
        mesh.indices.reserve(nt * 3);
        for (size_t t = 0; t < nt; ++t) {
          if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            // glTF: {p_i, p_(i+1+i%2), p_(i+2-i%2)}
            mesh.indices.push_back(idx[t]);
            mesh.indices.push_back(idx[t + 1 + t % 2]);
            mesh.indices.push_back(idx[t + 2 - t % 2]);
          } else {  // fan: {p_(i+1), p_(i+2), p_0}
            mesh.indices.push_back(idx[t + 1]);
            mesh.indices.push_back(idx[t + 2]);
            mesh.indices.push_back(idx[0]);
          }
        }
      }
      if (flip)
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
          std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
      if (mesh.indices.empty()) continue;  // nothing to draw
      scene_.meshes.push_back(std::move(mesh));
    }
  }

  std::string path_;
  tinygltf::Model model_;
  std::string warn_;
  Scene scene_;
  std::optional<SemanticClass> default_class_;
};

}  // namespace

Scene loadGltfScene(const std::string& path) { return Loader(path).load(); }

}  // namespace vilivo::sim
