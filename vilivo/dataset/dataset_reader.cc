#include "vilivo/dataset/dataset_reader.h"

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <sstream>

#include "vilivo/core/error.h"
#include "vilivo/core/file_io.h"
#include "vilivo/dataset/dataset_files.h"
#include "vilivo/dataset/manifest.h"
#include "vilivo/dataset/png_decoder.h"

namespace vilivo {

nlohmann::json readManifestJson(const std::string& path) {
  try {
    return nlohmann::json::parse(readFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", "valid JSON", e.what());
  }
}

ManifestHeader checkManifestHeader(const nlohmann::json& m, const std::string& where) {
  if (!m.is_object() || !m.contains("format") || !m["format"].is_string() ||
      m["format"].get<std::string>() != kDatasetFormat)
    throw InputError(where, "format", std::string("\"") + kDatasetFormat + "\"");
  if (!m.contains("version") || !m["version"].is_number_integer() || m["version"].get<int>() != kDatasetVersion)
    throw InputError(where, "version", std::to_string(kDatasetVersion));
  if (!m.contains("frames") || !m["frames"].is_number_unsigned())
    throw InputError(where, "frames", "a frame count");
  ManifestHeader h;
  h.frames = m["frames"].get<size_t>();
  if (m.contains("rgb_format") && !m["rgb_format"].is_string())
    throw InputError(where, "rgb_format", "png or jpg", m["rgb_format"].dump());
  h.rgb_format = m.value("rgb_format", std::string("png"));
  if (h.rgb_format != "png" && h.rgb_format != "jpg") throw InputError(where, "rgb_format", "png or jpg", h.rgb_format);
  return h;
}

namespace {

bool isSha256Hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (const char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

bool staysInside(const std::string& rel) {
  const std::filesystem::path p(rel);
  if (rel.empty() || p.is_absolute()) return false;
  for (const std::filesystem::path& part : p)
    if (part == ".." || part == ".") return false;
  return true;
}

}  // namespace

Manifest checkManifest(const nlohmann::json& j, const std::string& where) {
  Manifest m;
  m.header = checkManifestHeader(j, where);
  for (const auto& [key, flag] : {std::pair<const char*, bool*>{"labels", &m.labels}, {"free_space", &m.free_space},
                                  {"ground_truth", &m.ground_truth}}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_boolean()) throw InputError(where, key, "true or false", j[key].dump());
    *flag = j[key].get<bool>();
  }
  if (!j.contains("cameras") || !j["cameras"].is_array() || j["cameras"].empty())
    throw InputError(where, "cameras", "a list of camera names");
  for (const auto& c : j["cameras"]) {
    if (!c.is_string()) throw InputError(where, "cameras", "camera names (strings)", c.dump());
    m.cameras.push_back(c.get<std::string>());
  }
  if (!j.contains("files") || !j["files"].is_object() || j["files"].empty())
    throw InputError(where, "files", "an object of relative paths and their SHA-256 (hex)",
                     j.contains("files") ? std::string(j["files"].type_name()) : "none");
  for (auto it = j["files"].begin(); it != j["files"].end(); ++it) {
    if (!staysInside(it.key()))
      throw InputError(where, "files", "paths inside the dataset (relative, no '..')", "'" + it.key() + "'");
    if (!it.value().is_string() || !isSha256Hex(it.value().get<std::string>()))
      throw InputError(where, "files." + it.key(), "a SHA-256 of 64 lowercase hex digits", it.value().dump());
    m.files.emplace(it.key(), it.value().get<std::string>());
  }
  if (j.contains("dropped_images")) {
    if (!j["dropped_images"].is_array())
      throw InputError(where, "dropped_images", "a list of the camera images a dropout left out", j["dropped_images"].type_name());
    for (const auto& d : j["dropped_images"]) {
      const std::string rel = d.is_string() ? d.get<std::string>() : d.dump();
      const std::filesystem::path p(rel);
      const bool rgb_path = d.is_string() && staysInside(rel) && p.parent_path().filename() == "rgb" &&
                            p.extension() == "." + m.header.rgb_format;
      if (!rgb_path || m.files.count(rel))
        throw InputError(where, "dropped_images", "camera images (cameras/<camera>/rgb/<frame>) that files does not list",
                         "'" + rel + "'");
      m.dropped_images.insert(rel);
    }
  }
  const size_t per_frame = (m.labels ? 2 : 1) * m.cameras.size() + (m.free_space ? 1 : 0);
  if (m.header.frames > (m.files.size() + m.dropped_images.size()) / per_frame)  // before the list below is made of it
    throw InputError(where, "files", "every file of the dataset listed (" + std::to_string(per_frame) + " a frame)",
                     std::to_string(m.files.size()) + " files for " + std::to_string(m.header.frames) + " frames");
  std::vector<std::string> expected = {"calibration/rig.yaml", "frames.csv", "odometry.csv"};
  if (m.ground_truth) expected.push_back("groundtruth.tum");
  for (size_t f = 0; f < m.header.frames; ++f) {
    const std::string stem = frameStem(f);
    for (const std::string& c : m.cameras) {
      const std::string rgb = "cameras/" + c + "/rgb/" + stem + "." + m.header.rgb_format;
      if (!m.dropped_images.count(rgb)) expected.push_back(rgb);
      if (m.labels) expected.push_back("cameras/" + c + "/label/" + stem + ".png");
    }
    if (m.free_space) expected.push_back("free_space/" + stem + ".png");
  }
  for (const std::string& e : expected)
    if (!m.files.count(e)) throw InputError(where, "files", "every file of the dataset listed", "'" + e + "' missing");
  return m;
}


namespace fs = std::filesystem;

std::string frameStem(size_t frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", frame);
  return buf;
}

DatasetReader::DatasetReader(const std::string& dir, bool allow_incomplete, bool verify) : dir_(dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "", "a dataset folder (docs/dataset-format.md)", "no such folder");
  const std::string manifest_path = (fs::path(dir) / "manifest.json").string();
  bool have_manifest = fs::exists(manifest_path);
  if (!have_manifest && !allow_incomplete)
    throw InputError(manifest_path, "", "a complete dataset (manifest.json is written last)",
                     "no manifest: an interrupted render? run `vilivo sim` again to resume it");
  size_t manifest_frames = 0;
  bool manifest_labels = true;
  std::vector<std::string> manifest_cameras;
  if (have_manifest) {
    Manifest m = checkManifest(readManifestJson(manifest_path), manifest_path);
    manifest_frames = m.header.frames;
    manifest_cameras = std::move(m.cameras);
    manifest_labels = m.labels;
    dropped_images_ = m.dropped_images.size();
    rgb_extension_ = "." + m.header.rgb_format;
    if (verify) hashes_ = std::move(m.files);
  }
  const std::string rig_path = (fs::path(dir) / "calibration" / "rig.yaml").string();
  rig_ = parseRig(checkedText("calibration/rig.yaml", readRigFile(rig_path)), rig_path);
  if (have_manifest) {
    std::vector<std::string> names;
    for (const RigCamera& c : rig_.cameras) names.push_back(c.name);
    if (names != manifest_cameras) {
      std::string listed;
      for (const std::string& c : manifest_cameras) listed += (listed.empty() ? "" : ", ") + c;
      throw InputError(manifest_path, "cameras", "the cameras of calibration/rig.yaml, in its order", listed);
    }
  }
  const std::string frames_path = (fs::path(dir) / "frames.csv").string();
  timestamps_ = parseFramesCsv(checkedText("frames.csv", readFile(frames_path)), frames_path);
  if (have_manifest && manifest_frames != timestamps_.size())
    throw InputError(manifest_path, "frames", std::to_string(timestamps_.size()) + " (the lines of frames.csv)",
                     std::to_string(manifest_frames));
  const std::string odo_path = (fs::path(dir) / "odometry.csv").string();
  if (fs::exists(odo_path)) odometry_ = parseOdometryCsv(checkedText("odometry.csv", readFile(odo_path)), odo_path);
  const std::string gt_path = (fs::path(dir) / "groundtruth.tum").string();
  if (fs::exists(gt_path)) {
    std::istringstream in(checkedText("groundtruth.tum", readFile(gt_path)));
    ground_truth_ = parseTum(in, gt_path);
  }
  has_labels_ = manifest_labels && !rig_.cameras.empty() &&
                fs::is_directory(fs::path(dir) / "cameras" / rig_.cameras[0].name / "label");
  if (!have_manifest && !rig_.cameras.empty()) {
    const fs::path jpg = fs::path(dir) / "cameras" / rig_.cameras[0].name / "rgb" / (frameStem(0) + ".jpg");
    if (fs::exists(jpg)) rgb_extension_ = ".jpg";
  }
}

void DatasetReader::checkHash(const std::string& rel, const uint8_t* data, size_t size) const {
  const auto it = hashes_.find(rel);
  if (it == hashes_.end()) return;
  if (sha256Hex(data, size) != it->second)
    throw InputError((fs::path(dir_) / rel).string(), "sha256", "the manifest's " + it->second.substr(0, 12) + "...",
                     "a different file (damaged or replaced after the render; `vilivo dataset verify` lists them)");
}

std::string DatasetReader::checkedText(const std::string& rel, std::string bytes) const {
  checkHash(rel, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  return bytes;
}

std::string DatasetReader::rgbPath(const std::string& camera, size_t frame) const {
  return (fs::path(dir_) / rgbFile(camera, frame)).string();
}

std::string DatasetReader::rgbFile(const std::string& camera, size_t frame) const {
  return "cameras/" + camera + "/rgb/" + frameStem(frame) + rgb_extension_;
}

std::string DatasetReader::rgbBytes(const std::string& camera, size_t frame) const {
  const std::string rel = rgbFile(camera, frame);
  const std::string path = (fs::path(dir_) / rel).string();
  if (!fs::exists(path)) throw InputError(path, "", "an image file", "missing");
  return checkedText(rel, readFile(path));
}

// The file's pixels as cv::imread(path, flags) gives them; the dataset's own PNGs through the
// fast decoder (png_decoder.h), anything else through OpenCV. The bytes are checked against the
// manifest's hash before they are decoded (a file that differs throws even when missing_ok).
cv::Mat DatasetReader::readImage(const std::string& rel, int flags, int type, int width, int height,
                                 bool missing_ok) const {
  const std::string path = (fs::path(dir_) / rel).string();
  if (!fs::exists(path)) {
    if (missing_ok) return {};
    throw InputError(path, "", "an image file", "missing");
  }
  const FileBytes bytes(path);
  checkHash(rel, bytes.data(), bytes.size());
  if (missing_ok) {
    try {
      return decodeImage(rel, flags, type, width, height, bytes);
    } catch (const InputError&) {
      return {};
    }
  }
  return decodeImage(rel, flags, type, width, height, bytes);
}

cv::Mat DatasetReader::decodeImage(const std::string& rel, int flags, int type, int width, int height,
                                   const FileBytes& bytes) const {
  const std::string path = (fs::path(dir_) / rel).string();
  const uint8_t* data = bytes.data();
  cv::Mat m;
  if (!((flags == cv::IMREAD_COLOR || flags == cv::IMREAD_UNCHANGED) &&
        decodeSimplePng(data, bytes.size(), flags == cv::IMREAD_COLOR, &m)) &&
      bytes.size() > 0 && bytes.size() <= static_cast<size_t>(INT32_MAX))
    m = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<uint8_t*>(data)), flags);
  if (m.empty()) throw InputError(path, "", "a readable image", "corrupt or unreadable");
  if (m.type() != type) throw InputError(path, "", "an image of the dataset's pixel type", "another type");
  if (m.cols != width || m.rows != height)
    throw InputError(path, "", std::to_string(width) + "x" + std::to_string(height) + " pixels",
                     std::to_string(m.cols) + "x" + std::to_string(m.rows));
  return m;
}

cv::Mat DatasetReader::rgb(const std::string& camera, size_t frame) const {
  const RigCamera* c = rig_.find(camera);
  if (!c) throw InputError(dir_, "camera", "a camera of the rig", "'" + camera + "'");
  if (frame >= frameCount()) throw InputError(dir_, "frame", "a frame below " + std::to_string(frameCount()), std::to_string(frame));
  return readImage(rgbFile(camera, frame), cv::IMREAD_COLOR, CV_8UC3, c->model->width(), c->model->height(),
                   /*missing_ok=*/false);
}

cv::Mat DatasetReader::label(const std::string& camera, size_t frame) const {
  const RigCamera* c = rig_.find(camera);
  if (!c) throw InputError(dir_, "camera", "a camera of the rig", "'" + camera + "'");
  if (!fs::is_directory(fs::path(dir_) / "cameras" / camera / "label")) return {};
  return readImage("cameras/" + camera + "/label/" + frameStem(frame) + ".png", cv::IMREAD_UNCHANGED, CV_8UC1,
                   c->model->width(), c->model->height(), /*missing_ok=*/false);
}

// The frame's images (an RGB and a label image per camera, the free space) are decoded side by
// side: PNG decoding is most of what reading a frame costs. Each image is a pure function of its
// file, so the frame is the same whatever the thread count; the first error, in file order, is the
// one reported.
SequenceFrame DatasetReader::frame(size_t frame) const {
  if (frame >= frameCount()) throw InputError(dir_, "frame", "a frame below " + std::to_string(frameCount()), std::to_string(frame));
  const size_t cameras = rig_.cameras.size();
  std::vector<cv::Mat> images(2 * cameras + 1);
  std::vector<std::exception_ptr> errors(images.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(images.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      try {
        const size_t k = static_cast<size_t>(i);
        if (k == 2 * cameras) {
          images[k] = freeSpace(frame);
        } else if (k % 2 == 0) {
          // A missing or unreadable camera image is left empty (the tracker goes on); one that
          // differs from the manifest's hash is an error.
          const RigCamera& c = rig_.cameras[k / 2];
          images[k] = readImage(rgbFile(c.name, frame), cv::IMREAD_COLOR, CV_8UC3, c.model->width(),
                                c.model->height(), /*missing_ok=*/true);
        } else {
          images[k] = label(rig_.cameras[k / 2].name, frame);
        }
      } catch (...) {
        errors[static_cast<size_t>(i)] = std::current_exception();
      }
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  SequenceFrame f;
  for (size_t c = 0; c < cameras; ++c) {
    f.rgb.push_back(images[2 * c]);
    f.label.push_back(images[2 * c + 1]);
  }
  f.free_space = images[2 * cameras];
  return f;
}

cv::Mat DatasetReader::freeSpace(size_t frame) const {
  if (!fs::is_directory(fs::path(dir_) / "free_space")) return {};
  return readImage("free_space/" + frameStem(frame) + ".png", cv::IMREAD_UNCHANGED, CV_8UC1, 384, 384,
                   /*missing_ok=*/false);
}

}  // namespace vilivo
