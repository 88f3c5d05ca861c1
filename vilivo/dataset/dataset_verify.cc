#include "vilivo/dataset/dataset_verify.h"

#include <filesystem>

#include "vilivo/core/error.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/manifest.h"

namespace vilivo {

namespace fs = std::filesystem;

DatasetVerification verifyDataset(const std::string& dir) {
  const std::string where = (fs::path(dir) / "manifest.json").string();
  if (!fs::exists(where))
    throw InputError(where, "", "a complete dataset (manifest.json is written last)", "no manifest");
  const Manifest m = checkManifest(readManifestJson(where), where);
  DatasetVerification v;
  v.frames = m.header.frames;
  for (const auto& [rel, sha] : m.files) {
    const std::string path = (fs::path(dir) / rel).string();
    if (!fs::is_regular_file(path)) throw InputError(path, "", "the file the manifest lists", "no such file");
    if (sha256File(path) != sha)
      throw InputError(path, "sha256", "the manifest's " + sha.substr(0, 12) + "...",
                       "a different file (damaged or replaced after the render)");
    ++v.files;
  }
  return v;
}

}  // namespace vilivo
