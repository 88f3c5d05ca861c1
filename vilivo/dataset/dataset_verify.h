// vilivo dataset verify: a dataset against its manifest. The manifest (docs/dataset-format.md)
// lists every file with its SHA-256; verification checks the manifest's schema, that each listed
// path stays inside the dataset, that the frames' images are all listed, and every file's hash.
#pragma once

#include <cstddef>
#include <string>

namespace vilivo {

struct DatasetVerification {
  size_t files = 0;   // files whose hash was checked
  size_t frames = 0;  // frames of the dataset
};

// Throws InputError naming the manifest's field, or the first file that is missing or differs.
DatasetVerification verifyDataset(const std::string& dir);

}  // namespace vilivo
