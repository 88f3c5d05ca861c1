// Argument forms that several subcommands share.
#pragma once

#include <cstddef>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "vilivo/core/rig.h"
#include "vilivo/frontend/noisy_segmenter.h"
#include "vilivo/frontend/surround_view.h"

namespace CLI {
class App;
}

namespace vilivo::cli {

// The options that `run` and `experiment` share for the fusion: --fusion information|paper and
// --allow-missing.
void addFusionOptions(CLI::App* command, std::string* fusion, bool* allow_missing);
// --noise-preset NAME: the noisy segmenter's errors from a named preset (fitted, harsh) instead of
// the scenario's segmentation_noise block.
void addNoisePresetOption(CLI::App* command, std::string* preset);
// The preset's noise with `noise`'s seed, or `noise` unchanged when preset is empty.
SegmentationNoiseParams withNoisePreset(const SegmentationNoiseParams& noise, const std::string& preset);

// --no-verify: read a dataset without checking its files against the manifest's SHA-256 (for a
// dataset edited on purpose; `vilivo dataset verify` says what differs).
void addNoVerifyOption(CLI::App* command, bool* no_verify);

// How the surround view is made, from the command line: --ground-mapping extrinsics|homography,
// --seam-blend band|resolution, --seam-band-m M (vilivo/frontend/surround_view.h).
struct SurroundViewChoice {
  std::string ground_mapping = "extrinsics";
  std::string seam_blend = "band";
  double seam_band_m = SurroundViewOptions{}.seam_band_m;
};
void addSurroundViewOptions(CLI::App* command, SurroundViewChoice* choice);
// The options chosen, for `rig`; throws InputError naming `where` (the rig's file) and the camera
// without a ground homography when --ground-mapping homography was asked for.
SurroundViewOptions surroundViewOptions(const SurroundViewChoice& choice, const Rig& rig, const std::string& where);

// The segmenter for a dataset: `requested`, or when it is empty `with_labels` where the dataset
// has label images and onnx where it has none (a recording). Throws InputError naming `where`
// and --segmenter when a segmenter that reads labels is asked for a dataset without them.
std::string segmenterForDataset(const std::string& requested, bool has_labels, const std::string& with_labels,
                                const std::string& where);

// "A:B" (B exclusive; either side may be empty) into [first, end); `end` keeps its value when B
// is empty. Throws InputError naming --frames.
void parseFrames(const std::string& s, size_t* first, size_t* end);

// "WxH" into width and height, each side 1 to kMaxImageSide (vilivo/core/rig.h); an empty string
// leaves them as they are. Throws InputError naming --resolution.
void parseResolution(const std::string& s, int* width, int* height);

// Creates `dir` if needed and checks that a file can be written in it, before any work: throws
// InputError naming the folder and -o otherwise (a read-only or full disk fails here, not after
// the run).
void requireWritableFolder(const std::string& dir);

// The images of a rig's cameras from the command line: CAMERA=FILE each, or FILE in rig order.
// An image of another size than its camera's but the same aspect ratio takes the lens scaled to it
// (rig_out's camera changed). Throws InputError naming the file or the camera.
std::vector<cv::Mat> readRigImages(Rig* rig_out, const std::vector<std::string>& images, const std::string& where);

// More than this share of the camera images missing or unreadable, and a run is not to be trusted.
inline constexpr double kMaxMissingImageShare = 0.01;

// True (and says so on stderr, with the counts and --allow-missing) when more than
// kMaxMissingImageShare of `images` were missing and `allow` is false.
bool missingImagesBeyondLimit(size_t missing, size_t images, bool allow);

}  // namespace vilivo::cli
