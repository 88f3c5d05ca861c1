#include "cli/arguments.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

#include "eval/experiment/scenario_noise.h"
#include "sim/trajectory/scenario.h"
#include "vilivo/core/error.h"

namespace vilivo::cli {

void parseFrames(const std::string& s, size_t* first, size_t* end) {
  const auto colon = s.find(':');
  auto num = [&](const std::string& t, size_t dflt) -> size_t {
    if (t.empty()) return dflt;
    char* e = nullptr;
    const long long v = std::strtoll(t.c_str(), &e, 10);
    if (*e != '\0' || v < 0) throw InputError("", "--frames", "A:B with frame numbers >= 0 (B exclusive)", "'" + s + "'");
    return static_cast<size_t>(v);
  };
  if (colon == std::string::npos) throw InputError("", "--frames", "A:B (B exclusive)", "'" + s + "'");
  *first = num(s.substr(0, colon), 0);
  *end = num(s.substr(colon + 1), *end);
  if (*end <= *first) throw InputError("", "--frames", "A < B", "'" + s + "'");
}

void parseResolution(const std::string& s, int* width, int* height) {
  if (s.empty()) return;
  char tail = 0;
  long long w = 0, h = 0;
  if (std::sscanf(s.c_str(), "%lldx%lld%c", &w, &h, &tail) != 2 || w <= 0 || h <= 0)
    throw InputError("", "--resolution", "WxH, e.g. 640x400", "'" + s + "'");
  if (w > kMaxImageSide || h > kMaxImageSide)
    throw InputError("", "--resolution", "each side at most " + std::to_string(kMaxImageSide) + " pixels",
                     "'" + s + "'");
  *width = static_cast<int>(w);
  *height = static_cast<int>(h);
}

void addFusionOptions(CLI::App* command, std::string* fusion, bool* allow_missing) {
  command
      ->add_option("--fusion", *fusion,
                   "How scans and features are weighed: information (default: measured weights, the odometry prior, the "
                   "consistency gate, the CAN-model odometry check) or paper (w1 = 1, w2 = 0.1, 0.2 m / 0.1 rad)")
      ->check(CLI::IsMember({"information", "paper"}));
  command->add_flag("--allow-missing", *allow_missing,
                    "Exit 0 even when more than 1 % of the camera images are missing or unreadable");
}

void addNoVerifyOption(CLI::App* command, bool* no_verify) {
  command->add_flag("--no-verify", *no_verify,
                    "Read the dataset without checking each file against the manifest's SHA-256 (a dataset edited on "
                    "purpose; `vilivo dataset verify` lists what differs)");
}

void addSurroundViewOptions(CLI::App* command, SurroundViewChoice* choice) {
  command->add_option("--ground-mapping", choice->ground_mapping,
                      "How a ground point finds its fisheye pixel: extrinsics (T_B_C, the default) or homography (the "
                      "ground homographies a floor calibration gave, kept in the rig)")
      ->check(CLI::IsMember({"extrinsics", "homography"}));
  command->add_option("--seam-blend", choice->seam_blend,
                      "band (the best camera, cross-faded with its neighbour over --seam-band-m at a seam; the "
                      "default) or resolution (the two best cameras wherever both see, by their ground resolution)")
      ->check(CLI::IsMember({"band", "resolution"}));
  command->add_option("--seam-band-m", choice->seam_band_m, "Width of the cross-fade across a seam (default 0.4; 0: a hard seam)")
      ->check(CLI::Range(0.0, 5.0));
}

SurroundViewOptions surroundViewOptions(const SurroundViewChoice& choice, const Rig& rig, const std::string& where) {
  SurroundViewOptions o;
  o.seam = choice.seam_blend == "resolution" ? SeamBlend::kResolution : SeamBlend::kBand;
  o.seam_band_m = choice.seam_band_m;
  if (choice.ground_mapping == "homography") {
    requireGroundHomographies(rig, where);
    o.ground_mapping = GroundMapping::kHomography;
  }
  return o;
}

std::string segmenterForDataset(const std::string& requested, bool has_labels, const std::string& with_labels,
                                const std::string& where) {
  const std::string name = !requested.empty() ? requested : has_labels ? with_labels : "onnx";
  if (!has_labels && name != "onnx")
    throw InputError(where, "--segmenter",
                     "onnx for a dataset without label images (a recording: no cameras/<name>/label/), not " + name);
  return name;
}

void addNoisePresetOption(CLI::App* command, std::string* preset) {
  command
      ->add_option("--noise-preset", *preset,
                   "The noisy segmenter's errors from a preset instead of the scenario's segmentation_noise: fitted (to "
                   "the shipped network, docs/segmenters.md) or harsh (the pre-fit values, for stress tests)")
      ->check(CLI::IsMember(sim::SegmentationNoise::presetNames()));
}

SegmentationNoiseParams withNoisePreset(const SegmentationNoiseParams& noise, const std::string& preset) {
  if (preset.empty()) return noise;
  return eval::frontEndNoise(sim::SegmentationNoise::fromPreset(preset, "--noise-preset"), noise.seed);
}

void requireWritableFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "-o", "a folder that can be created", ec.message());
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "-o", "a folder", "another kind of file");
  const fs::path probe = fs::path(dir) / (".vilivo-write-test." + std::to_string(::getpid()));
  // A byte written and flushed through the descriptor: a read-only folder fails at open, a full
  // disk at write (errno says which).
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const bool wrote = fd >= 0 && ::write(fd, "x", 1) == 1 && ::fsync(fd) == 0;
  const int err = errno;
  if (fd >= 0) ::close(fd);
  fs::remove(probe, ec);
  if (!wrote)
    throw InputError(dir, "-o", "a folder this user can write", std::string("writing a file there failed: ") + std::strerror(err));
}

bool missingImagesBeyondLimit(size_t missing, size_t images, bool allow) {
  if (images == 0 || static_cast<double>(missing) <= kMaxMissingImageShare * static_cast<double>(images))
    return false;
  std::fprintf(stderr,
               "%s: %zu of %zu camera images were missing or unreadable (%.1f %%, more than %.0f %%); the "
               "outputs are written (diagnostics.csv: missing_images per frame), but the run is not to "
               "be trusted; --allow-missing accepts it\n",
               allow ? "warning" : "error", missing, images, 100.0 * missing / images, 100.0 * kMaxMissingImageShare);
  return !allow;
}

// Any images of the rig's cameras: CAMERA=FILE each, or FILE in rig order. An image of another
// size than its camera's, with the same aspect ratio, takes the lens scaled to it.
std::vector<cv::Mat> readRigImages(Rig* rig_out, const std::vector<std::string>& images, const std::string& where) {
  Rig& rig = *rig_out;
  std::vector<std::string> files(rig.cameras.size());
  const bool named = !images.empty() && images[0].find('=') != std::string::npos;
  if (!named && images.size() != rig.cameras.size())
    throw InputError(where, "IMAGES", std::to_string(rig.cameras.size()) + " images, one per camera in rig order (or CAMERA=FILE each)",
                     std::to_string(images.size()));
  for (size_t i = 0; i < images.size(); ++i) {
    if (!named) {
      files[i] = images[i];
      continue;
    }
    const size_t eq = images[i].find('=');
    if (eq == std::string::npos) throw InputError("", "IMAGES", "CAMERA=FILE for every image", "'" + images[i] + "'");
    const std::string name = images[i].substr(0, eq);
    size_t k = 0;
    while (k < rig.cameras.size() && rig.cameras[k].name != name) ++k;
    if (k == rig.cameras.size()) throw InputError(where, "cameras", "a camera named '" + name + "'", "none");
    files[k] = images[i].substr(eq + 1);
  }
  std::vector<cv::Mat> out;
  for (size_t k = 0; k < rig.cameras.size(); ++k) {
    RigCamera& c = rig.cameras[k];
    if (files[k].empty()) throw InputError("", "IMAGES", "an image for camera '" + c.name + "'", "none");
    const cv::Mat img = cv::imread(files[k], cv::IMREAD_COLOR);
    if (img.empty()) throw InputError(files[k], "", "a readable image (PNG or JPEG)", "missing or unreadable");
    if (img.cols != c.model->width() || img.rows != c.model->height()) {
      const double s = static_cast<double>(img.cols) / c.model->width();
      if (std::abs(s * c.model->height() - img.rows) > 0.5)
        throw InputError(files[k], "camera " + c.name,
                         std::to_string(c.model->width()) + "x" + std::to_string(c.model->height()) +
                             " pixels or a scale of it (the calibration's resolution)",
                         std::to_string(img.cols) + "x" + std::to_string(img.rows));
      c = c.scaled(s);
    }
    out.push_back(img);
  }
  return out;
}

}  // namespace vilivo::cli
