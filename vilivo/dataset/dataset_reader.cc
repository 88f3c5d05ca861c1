#include "vilivo/dataset/dataset_reader.h"

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>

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


namespace fs = std::filesystem;

std::string frameStem(size_t frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", frame);
  return buf;
}

DatasetReader::DatasetReader(const std::string& dir, bool allow_incomplete) : dir_(dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "", "a dataset folder (docs/dataset-format.md)", "no such folder");
  const std::string manifest_path = (fs::path(dir) / "manifest.json").string();
  bool have_manifest = fs::exists(manifest_path);
  if (!have_manifest && !allow_incomplete)
    throw InputError(manifest_path, "", "a complete dataset (manifest.json is written last)",
                     "no manifest: an interrupted render? run `vilivo sim` again to resume it");
  size_t manifest_frames = 0;
  if (have_manifest) {
    const ManifestHeader h = checkManifestHeader(readManifestJson(manifest_path), manifest_path);
    manifest_frames = h.frames;
    rgb_extension_ = "." + h.rgb_format;
  }
  rig_ = loadRig((fs::path(dir) / "calibration" / "rig.yaml").string());
  const std::string frames_path = (fs::path(dir) / "frames.csv").string();
  timestamps_ = parseFramesCsv(readFile(frames_path), frames_path);
  if (have_manifest && manifest_frames != timestamps_.size())
    throw InputError(manifest_path, "frames", std::to_string(timestamps_.size()) + " (the lines of frames.csv)",
                     std::to_string(manifest_frames));
  const std::string odo_path = (fs::path(dir) / "odometry.csv").string();
  if (fs::exists(odo_path)) odometry_ = parseOdometryCsv(readFile(odo_path), odo_path);
  const std::string gt_path = (fs::path(dir) / "groundtruth.tum").string();
  if (fs::exists(gt_path)) ground_truth_ = readTum(gt_path);
  if (!have_manifest && !rig_.cameras.empty()) {
    const fs::path jpg = fs::path(dir) / "cameras" / rig_.cameras[0].name / "rgb" / (frameStem(0) + ".jpg");
    if (fs::exists(jpg)) rgb_extension_ = ".jpg";
  }
}

std::string DatasetReader::rgbPath(const std::string& camera, size_t frame) const {
  return (fs::path(dir_) / "cameras" / camera / "rgb" / (frameStem(frame) + rgb_extension_)).string();
}

namespace {

// The file's pixels as cv::imread(path, flags) gives them; the dataset's own PNGs through the
// fast decoder (png_decoder.h), anything else through OpenCV.
cv::Mat decodeImage(const std::string& path, int flags) {
  const FileBytes bytes(path);
  const uint8_t* data = bytes.data();
  cv::Mat m;
  if ((flags == cv::IMREAD_COLOR || flags == cv::IMREAD_UNCHANGED) &&
      decodeSimplePng(data, bytes.size(), flags == cv::IMREAD_COLOR, &m))
    return m;
  if (bytes.size() == 0 || bytes.size() > static_cast<size_t>(INT32_MAX)) return m;  // unreadable
  return cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<uint8_t*>(data)), flags);
}

cv::Mat readImage(const std::string& path, int flags, int type, int width, int height) {
  if (!fs::exists(path)) throw InputError(path, "", "an image file", "missing");
  cv::Mat m = decodeImage(path, flags);
  if (m.empty()) throw InputError(path, "", "a readable image", "corrupt or unreadable");
  if (m.type() != type) throw InputError(path, "", "an image of the dataset's pixel type", "another type");
  if (m.cols != width || m.rows != height)
    throw InputError(path, "", std::to_string(width) + "x" + std::to_string(height) + " pixels",
                     std::to_string(m.cols) + "x" + std::to_string(m.rows));
  return m;
}

}  // namespace

cv::Mat DatasetReader::rgb(const std::string& camera, size_t frame) const {
  const RigCamera* c = rig_.find(camera);
  if (!c) throw InputError(dir_, "camera", "a camera of the rig", "'" + camera + "'");
  if (frame >= frameCount()) throw InputError(dir_, "frame", "a frame below " + std::to_string(frameCount()), std::to_string(frame));
  return readImage(rgbPath(camera, frame), cv::IMREAD_COLOR, CV_8UC3, c->model->width(), c->model->height());
}

cv::Mat DatasetReader::label(const std::string& camera, size_t frame) const {
  const RigCamera* c = rig_.find(camera);
  if (!c) throw InputError(dir_, "camera", "a camera of the rig", "'" + camera + "'");
  const fs::path d = fs::path(dir_) / "cameras" / camera / "label";
  if (!fs::is_directory(d)) return {};
  return readImage((d / (frameStem(frame) + ".png")).string(), cv::IMREAD_UNCHANGED, CV_8UC1,
                   c->model->width(), c->model->height());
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
          try {
            images[k] = rgb(rig_.cameras[k / 2].name, frame);
          } catch (const InputError&) {
            images[k] = cv::Mat();  // a missing or unreadable camera image: the tracker goes on
          }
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
  const fs::path d = fs::path(dir_) / "free_space";
  if (!fs::is_directory(d)) return {};
  return readImage((d / (frameStem(frame) + ".png")).string(), cv::IMREAD_UNCHANGED, CV_8UC1, 384, 384);
}

}  // namespace vilivo
