// libFuzzer target for a dataset's manifest.json header (checkManifestHeader, what DatasetReader and
// `vilivo dataset verify` read first): any JSON document either passes with a header a reader can
// use (a format and version it knows, a frame count, a known RGB format) or is an InputError naming
// the file; another exception, a crash or a sanitizer report is a finding. Built and run by
// scripts/fuzz.sh, seeded with manifests the dataset writer makes.
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "vilivo/core/error.h"
#include "vilivo/dataset/manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const nlohmann::json m = nlohmann::json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (m.is_discarded()) return 0;
  try {
    const vilivo::ManifestHeader h = vilivo::checkManifestHeader(m, "manifest.json");
    if (h.rgb_format != "png" && h.rgb_format != "jpg") std::abort();
  } catch (const vilivo::InputError&) {
  }
  return 0;
}
