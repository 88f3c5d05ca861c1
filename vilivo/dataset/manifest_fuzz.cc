// libFuzzer target for a dataset's manifest.json (checkManifest, what DatasetReader and `vilivo
// dataset verify` read first): any JSON document either passes with a manifest a reader can use (a
// format and version it knows, a frame count, a known RGB format, cameras, every frame's files
// listed inside the dataset with a hash) or is an InputError naming the file; another exception, a crash or a sanitizer report is a finding. Built and run by
// scripts/fuzz.sh, seeded with manifests the dataset writer makes.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "vilivo/core/error.h"
#include "vilivo/dataset/manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json m = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (m.is_discarded()) return 0;
  try {
    const vilivo::Manifest r = vilivo::checkManifest(m, "manifest.json");
    if (r.header.rgb_format != "png" && r.header.rgb_format != "jpg") std::abort();
    if (r.cameras.empty() || r.files.size() < r.header.frames) std::abort();
    for (const auto& [rel, sha] : r.files) {
      if (rel.empty() || rel[0] == '/' || sha.size() != 64) std::abort();
      for (const std::filesystem::path& part : std::filesystem::path(rel))
        if (part == "..") std::abort();
    }
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
