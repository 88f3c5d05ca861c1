#include "vilivo/dataset/dataset_verify.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "vilivo/core/error.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/dataset_reader.h"
#include "vilivo/dataset/manifest.h"

namespace vilivo {

namespace fs = std::filesystem;

namespace {

bool isSha256Hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (const char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

bool staysInside(const std::string& rel) {
  const fs::path p(rel);
  if (rel.empty() || p.is_absolute()) return false;
  for (const fs::path& part : p)
    if (part == ".." || part == ".") return false;
  return true;
}

}  // namespace

DatasetVerification verifyDataset(const std::string& dir) {
  const std::string where = (fs::path(dir) / "manifest.json").string();
  if (!fs::exists(where))
    throw InputError(where, "", "a complete dataset (manifest.json is written last)", "no manifest");
  const nlohmann::json m = readManifestJson(where);
  const ManifestHeader header = checkManifestHeader(m, where);
  if (!m.contains("cameras") || !m["cameras"].is_array() || m["cameras"].empty())
    throw InputError(where, "cameras", "a list of camera names");
  for (const auto& c : m["cameras"])
    if (!c.is_string()) throw InputError(where, "cameras", "camera names (strings)");
  const std::string& rgb = header.rgb_format;
  if (!m.contains("files") || !m["files"].is_object() || m["files"].empty())
    throw InputError(where, "files", "an object of relative paths and their SHA-256 (hex)",
                     m.contains("files") ? std::string(m["files"].type_name()) : "none");
  std::set<std::string> listed;
  for (auto it = m["files"].begin(); it != m["files"].end(); ++it) {
    if (!staysInside(it.key()))
      throw InputError(where, "files", "paths inside the dataset (relative, no '..')", "'" + it.key() + "'");
    if (!it.value().is_string() || !isSha256Hex(it.value().get<std::string>()))
      throw InputError(where, "files." + it.key(), "a SHA-256 of 64 lowercase hex digits", it.value().dump());
    listed.insert(it.key());
  }
  // Every frame's images are listed.
  const size_t frames = header.frames;
  std::vector<std::string> expected = {"calibration/rig.yaml", "frames.csv", "odometry.csv", "groundtruth.tum"};
  for (size_t f = 0; f < frames; ++f) {
    const std::string stem = frameStem(f);
    for (const auto& c : m["cameras"]) {
      expected.push_back("cameras/" + c.get<std::string>() + "/rgb/" + stem + "." + rgb);
      expected.push_back("cameras/" + c.get<std::string>() + "/label/" + stem + ".png");
    }
    expected.push_back("free_space/" + stem + ".png");
  }
  for (const std::string& e : expected)
    if (!listed.count(e)) throw InputError(where, "files", "every file of the dataset listed", "'" + e + "' missing");
  DatasetVerification v;
  v.frames = frames;
  for (auto it = m["files"].begin(); it != m["files"].end(); ++it) {
    const std::string path = (fs::path(dir) / it.key()).string();
    if (!fs::is_regular_file(path)) throw InputError(path, "", "the file the manifest lists", "no such file");
    if (sha256File(path) != it.value().get<std::string>())
      throw InputError(path, "sha256", "the manifest's " + it.value().get<std::string>().substr(0, 12) + "...",
                       "a different file (damaged or replaced after the render)");
    ++v.files;
  }
  return v;
}

}  // namespace vilivo
