// libFuzzer target for loadGltfScene: each input is written to a temporary file and loaded.
// The loader sniffs the "glTF" magic, so one file takes both .glb and .gltf (JSON) inputs.
// Only vilivo::InputError is an expected outcome; anything else (a crash, a sanitizer report,
// another exception, a hang) is a finding. Built and run by scripts/fuzz.sh.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "sim/scene/gltf_loader.h"
#include "vilivo/core/error.h"

namespace {

std::string tempPath() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir && *dir ? dir : "/tmp") + "/vilivo_gltf_fuzz_" +
           std::to_string(static_cast<long>(getpid())) + ".gltf";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = tempPath();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  if (size > 0 && std::fwrite(data, 1, size, f) != size) {
    std::fclose(f);
    return 0;
  }
  std::fclose(f);
  try {
    vilivo::sim::Scene scene = vilivo::sim::loadGltfScene(path);
    // Touch what the renderer will read: the loader promises valid indices and sizes.
    for (const vilivo::sim::Mesh& m : scene.meshes)
      for (uint32_t i : m.indices)
        if (i >= m.positions.size()) __builtin_trap();
    for (const vilivo::sim::TextureImage& t : scene.textures)
      if (t.pixels.size() != size_t(t.width) * size_t(t.height) * size_t(t.channels))
        __builtin_trap();
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
