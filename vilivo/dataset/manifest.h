// manifest.json (docs/dataset-format.md): its JSON and the header fields every reader checks, in
// one place for DatasetReader and `vilivo dataset verify`.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace vilivo {

struct ManifestHeader {
  size_t frames = 0;
  std::string rgb_format = "png";  // "png" or "jpg"
};

// The file parsed; throws InputError naming it for invalid JSON.
nlohmann::json readManifestJson(const std::string& path);

// format, version, frames and rgb_format checked; throws InputError naming `where` and the field.
ManifestHeader checkManifestHeader(const nlohmann::json& m, const std::string& where);

}  // namespace vilivo
