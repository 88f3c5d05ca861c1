// manifest.json (docs/dataset-format.md): its JSON and the header fields every reader checks, in
// one place for DatasetReader and `vilivo dataset verify`.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace vilivo {

struct ManifestHeader {
  size_t frames = 0;
  std::string rgb_format = "png";  // "png" or "jpg"
};

// The file parsed; throws InputError naming it for invalid JSON.
nlohmann::json readManifestJson(const std::string& path);

// format, version, frames and rgb_format checked; throws InputError naming `where` and the field.
ManifestHeader checkManifestHeader(const nlohmann::json& m, const std::string& where);

// The whole manifest: the header, the camera names and every file with its SHA-256.
struct Manifest {
  ManifestHeader header;
  // What the dataset has beside images, CAN and calibration: a recording of a real car has no
  // label images, no exact free space and often no ground truth (`labels`, `free_space`,
  // `ground_truth`: false in its manifest; absent means true, as the simulator writes).
  bool labels = true, free_space = true, ground_truth = true;
  std::vector<std::string> cameras;
  std::map<std::string, std::string> files;  // relative path -> SHA-256, 64 lower-case hex digits
  // Camera images a simulated dropout left out (a scenario's perturbations): no file, not in
  // `files`; a reader gives an empty image for them, as for any missing camera image.
  std::set<std::string> dropped_images;
};

// The header and the schema checked (cameras a list of names; files an object of relative paths
// inside the dataset, no '..', each with a SHA-256; every file of every frame listed); no file is
// read. Throws InputError naming `where` and the field, or the first file the list lacks.
Manifest checkManifest(const nlohmann::json& m, const std::string& where);

}  // namespace vilivo
