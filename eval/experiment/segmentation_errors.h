// A free-space segmenter's errors against the labels carried into the surround view, measured so
// that a network and the noise model (vilivo/frontend/noisy_segmenter.h) can be compared number
// for number, and the model fitted to the network (docs/segmenters.md, "The noise model's fit").
//
// What is measured, on the bird's-eye masks (pixels of the surround view, 0.04 m in the paper's):
//  - boundary displacement d at every boundary pixel of the labels (a free pixel with an obstacle
//    4-neighbour): how far the segmenter's boundary lies from it along the normal, > 0 where the
//    segmenter grows the obstacle (d = its distance to the segmenter's free space when the
//    segmenter calls the pixel obstacle, 1 - its distance to the segmenter's obstacles when free;
//    0 for a perfect segmenter). |d| above `boundary_cap_px` is a gross error (an object missed or
//    merged), counted apart and left out of the distribution;
//  - its spatial correlation between boundary pixels `correlation_distances_px` apart (pooled
//    Pearson over the frames) and its temporal correlation at the same view pixel `lags_frames`
//    frames apart (where that pixel is a boundary pixel in both frames);
//  - false obstacles: the segmenter's obstacle components in free space farther than the cap from
//    any labelled obstacle (count per frame, equivalent radius);
//  - missed obstacles: labelled obstacle components that the segmenter calls free for half their
//    area or more, by thickness (twice the largest inscribed radius, as the model's thin test);
//  - per semantic class, the share of its labelled obstacle pixels called free.
// Everything is a pure function of the masks added, in the order added.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "vilivo/core/bev_grid.h"

namespace vilivo::eval {

struct SegmentationErrorOptions {
  double boundary_cap_px = 12.0;
  std::vector<int> correlation_distances_px = {4, 8, 16, 32, 64};
  std::vector<int> lags_frames = {1, 2, 5, 10, 25, 50};
  // Upper edges of the thickness bins of the missed-obstacle rates; the last bin is open.
  std::vector<double> thickness_edges_px = {2, 4, 8, 16};
  // Upper edges of the range bins (distance from the view's centre, m) of the displacement's
  // spread; the last bin is open.
  std::vector<double> range_edges_m = {3, 4, 5, 6, 7, 8, 9};
  double metres_per_pixel = BevGrid::kPaperExtent / BevGrid::kPaperSize;  // the surround view's
  double min_false_obstacle_area_px = 3.0;  // smaller specks are not counted as objects
};

struct SegmentationErrors {
  size_t frames = 0;
  double iou_mean = 0.0;  // freeSpaceIoU against the labels

  // Boundary displacement, px (> 0 grows obstacles).
  size_t boundary_pixels = 0;      // all labelled boundary pixels seen
  double gross_fraction = 0.0;     // share with |d| > cap
  double displacement_mean_px = 0.0, displacement_std_px = 0.0;  // within the cap
  double displacement_spread_px = 0.0;  // interquartile range / 1.349
  std::array<double, 5> displacement_quantiles_px{};  // 5, 25, 50, 75, 95 %
  // Per range bin: the mean absolute displacement (what the fit matches: smooth in the model's
  // sigma, unlike quantiles of whole-pixel distances, and less swayed by the tails than the std),
  // mean, std and the robust spread (interquartile range / 1.349, the std of a
  // normal distribution with that IQR: the typical error, blind to the tails).
  std::vector<double> displacement_abs_by_range_px, displacement_mean_by_range_px, displacement_std_by_range_px,
      displacement_spread_by_range_px;
  std::vector<size_t> displacement_pixels_by_range;
  std::vector<double> spatial_correlation;   // per correlation_distances_px (NaN: no pairs)
  std::vector<size_t> spatial_pairs;
  std::vector<double> temporal_correlation;  // per lags_frames (NaN: no pairs)
  std::vector<size_t> temporal_pairs;

  // False obstacles.
  double false_obstacles_per_frame = 0.0;
  double false_obstacle_radius_px = 0.0;  // median of sqrt(area / pi); 0 when none
  double false_obstacle_mean_radius_px = 0.0;  // sqrt(mean area / pi)
  double false_obstacle_mean_range_m = 0.0;    // their centroids' mean distance from the view's centre
  double false_obstacle_area_fraction = 0.0;  // of the free area farther than the cap from obstacles
  std::vector<double> false_obstacles_per_frame_by_range;   // per range bin, by the centroid
  std::vector<double> false_obstacle_area_fraction_by_range;  // of that bin's free area farther than the cap

  // Missed obstacles, per thickness bin.
  std::vector<size_t> objects, objects_missed;
  double missed_area_fraction = 0.0;  // labelled obstacle pixels called free, all of them

  // Per class (by id): labelled obstacle pixels and the share called free.
  std::map<int, size_t> class_pixels;
  std::map<int, double> class_missed_fraction;
};

class SegmentationErrorMeter final {
 public:
  explicit SegmentationErrorMeter(SegmentationErrorOptions options = {});

  // truth: the carried labels' mask, segmented: the segmenter's (CV_8UC1, the same square size,
  // kMaskFree / kMaskObstacle / kMaskUnobserved). class_masks: optional, class id -> CV_8UC1
  // non-zero where the labels show that class. Frames must be added in increasing order.
  void add(uint64_t frame, const cv::Mat& truth, const cv::Mat& segmented,
           const std::map<int, cv::Mat>& class_masks = {});
  // Pools another meter's counts into this one (sequences measured apart, so that no temporal
  // pair spans two of them). Both must have the same options.
  void merge(const SegmentationErrorMeter& other);
  SegmentationErrors result() const;
  const SegmentationErrorOptions& options() const { return options_; }

 private:
  struct Moments {
    double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    void add(double x, double y);
    double correlation() const;
  };
  SegmentationErrorOptions options_;
  size_t frames_ = 0, boundary_pixels_ = 0, gross_ = 0;
  double iou_sum_ = 0.0;
  std::vector<float> displacements_;  // within the cap, in the order seen
  std::vector<std::vector<float>> by_range_;  // the same per range bin
  std::vector<Moments> spatial_, temporal_;
  std::vector<double> ring_n_, ring_s_, ring_ss_, ring_abs_;
  std::map<uint64_t, cv::Mat> recent_;  // frame -> d within the cap (NaN elsewhere), the last lags
  size_t false_count_ = 0;
  std::vector<float> false_radii_;
  std::vector<double> false_count_by_range_, false_area_by_range_, deep_free_by_range_;
  double false_range_sum_m_ = 0.0;
  double false_area_ = 0.0, deep_free_area_ = 0.0;
  std::vector<size_t> objects_, objects_missed_;
  double obstacle_area_ = 0.0, obstacle_missed_ = 0.0;
  std::map<int, size_t> class_pixels_, class_missed_;
};

// The errors as JSON (the field names above), and as a Markdown table beside another set
// (the network's and the model's fitted to it).
std::string segmentationErrorsJson(const SegmentationErrors& e, const SegmentationErrorOptions& o);
std::string segmentationErrorsTable(const std::vector<std::pair<std::string, SegmentationErrors>>& columns,
                                    const SegmentationErrorOptions& o);

}  // namespace vilivo::eval
