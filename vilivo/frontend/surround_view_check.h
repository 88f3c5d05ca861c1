// How good a calibration's surround view is, measured on a calibration pattern on the floor
// (a checkerboard cloth, as workshops use): per camera the checker squares' size where that camera
// dominates the view, and per pair of neighbouring cameras how far apart the same checker corners
// land in their two views (the seam offset, what makes lines break at a seam).
//
// Checker corners are found in each camera's own bird's-eye view (the surround view's table, that
// camera's taps alone): X-junctions where the diagonal quadrants at a quarter square agree in
// pairs and the pairs differ by a contrast threshold, refined to sub-pixel (cv::cornerSubPix).
// A band's square size is the median distance between corners one square apart along B's x or y
// (within 20 % of a square); a seam's offset the median distance between corners of the two cameras that
// match within half a square where both cameras see the ground within seam_window_m of the seam
// (where the two cameras' regions of the view touch, the line that a straight line crosses from
// one camera's colours into the other's).
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "vilivo/core/rig.h"
#include "vilivo/frontend/surround_view.h"

namespace vilivo {

struct SurroundViewCheckOptions {
  double square_m = 0.4;       // the pattern's square side
  double min_contrast = 40.0;  // grey levels between the two diagonal pairs of an X-junction
  double seam_window_m = 2.0;  // corners this near a seam measure its offset
  bool pictures = false;       // also draw each camera's own view with its corners
};

struct BandSquares {
  std::string camera;
  size_t corners = 0;     // checker corners found where this camera dominates
  size_t pairs = 0;         // pairs of neighbouring corners one square apart along x or y
  double square_m = 0.0;    // median distance of those pairs (0 when none)
  double square_x_m = 0.0;  // the same along B's x (the view's columns), and along B's y (rows)
  double square_y_m = 0.0;
};

struct SeamOffset {
  std::string camera_a, camera_b;
  size_t matches = 0;     // corners seen by both
  double median_m = 0.0;  // median distance between a corner's two views (0 when no matches)
  double max_m = 0.0;
};

struct SurroundViewCheck {
  std::vector<BandSquares> bands;  // in rig order
  std::vector<SeamOffset> seams;   // front-left, front-right, rear-left, rear-right
  // With options.pictures, per camera its own view (black where it sees nothing) with the corners
  // found: red where it dominates the view, blue elsewhere.
  std::vector<cv::Mat> pictures;
};

// `images`: one CV_8UC3 per rig camera, in rig order, of the cameras' resolutions.
SurroundViewCheck checkSurroundView(const SurroundView& view, const std::vector<cv::Mat>& images,
                                    const SurroundViewCheckOptions& options = {});

// X-junctions of a checkerboard in a grey image (CV_8UC1) where `where` (CV_8UC1) is set: the four
// diagonal samples at `d` pixels agree in pairs and the pairs differ by min_contrast grey levels;
// local maxima, refined by cv::cornerSubPix. d about a third of a square's side in pixels.
std::vector<cv::Point2f> checkerCorners(const cv::Mat& grey, const cv::Mat& where, int d, double min_contrast);

// One camera's own bird's-eye view (CV_8UC3, black where it sees nothing), and where it dominates
// (CV_8UC1, 255 where its blend weight is at least one half).
cv::Mat singleCameraView(const SurroundView& view, size_t camera, const cv::Mat& image, cv::Mat* dominant = nullptr);

}  // namespace vilivo
