#include "eval/experiment/segmentation_errors.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "vilivo/core/error.h"
#include "vilivo/frontend/free_space_segmenter.h"

namespace vilivo::eval {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Euclidean distance of every pixel to the nearest pixel where `zero_where` holds (0 there).
cv::Mat distanceTo(const cv::Mat& zero_where) {
  cv::Mat src = zero_where == 0;  // 255 away from the targets, 0 on them
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return dist;
}

double quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

void SegmentationErrorMeter::Moments::add(double x, double y) {
  n += 1;
  sx += x;
  sy += y;
  sxx += x * x;
  syy += y * y;
  sxy += x * y;
}

double SegmentationErrorMeter::Moments::correlation() const {
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  const double vx = sxx / n - (sx / n) * (sx / n), vy = syy / n - (sy / n) * (sy / n);
  const double c = sxy / n - (sx / n) * (sy / n);
  return vx > 0 && vy > 0 ? c / std::sqrt(vx * vy) : std::numeric_limits<double>::quiet_NaN();
}

SegmentationErrorMeter::SegmentationErrorMeter(SegmentationErrorOptions options)
    : options_(std::move(options)),
      by_range_(options_.range_edges_m.size() + 1),
      spatial_(options_.correlation_distances_px.size()),
      temporal_(options_.lags_frames.size()),
      ring_n_(options_.range_edges_m.size() + 1, 0.0),
      ring_s_(options_.range_edges_m.size() + 1, 0.0),
      ring_ss_(options_.range_edges_m.size() + 1, 0.0),
      ring_abs_(options_.range_edges_m.size() + 1, 0.0),
      objects_(options_.thickness_edges_px.size() + 1, 0),
      objects_missed_(options_.thickness_edges_px.size() + 1, 0) {
  VILIVO_CHECK_MSG(options_.boundary_cap_px > 0, "segmentation errors: the boundary cap must be > 0");
}

void SegmentationErrorMeter::add(uint64_t frame, const cv::Mat& truth, const cv::Mat& segmented,
                                 const std::map<int, cv::Mat>& class_masks) {
  VILIVO_CHECK_MSG(truth.type() == CV_8UC1 && segmented.type() == CV_8UC1 && truth.size() == segmented.size() &&
                       truth.rows == truth.cols,
                   "segmentation errors: the masks must be square CV_8UC1 of one size");
  VILIVO_CHECK_MSG(recent_.empty() || recent_.rbegin()->first < frame,
                   "segmentation errors: frames must be added in increasing order");
  const int n = truth.rows;
  const double cap = options_.boundary_cap_px;
  ++frames_;
  iou_sum_ += freeSpaceIoU(segmented, truth);

  const cv::Mat seg_obstacle = segmented == kMaskObstacle, seg_free = segmented == kMaskFree;
  const cv::Mat truth_obstacle = truth == kMaskObstacle, truth_free = truth == kMaskFree;
  const cv::Mat to_seg_obstacle = distanceTo(seg_obstacle);
  const cv::Mat to_seg_free = distanceTo(seg_free);
  const cv::Mat to_truth_obstacle = distanceTo(truth_obstacle);
  const cv::Mat inside_truth_obstacle = distanceTo(truth != kMaskObstacle);

  // Boundary displacement.
  cv::Mat d(n, n, CV_32F, cv::Scalar(kNaN));
  const double centre = (n - 1) / 2.0;
  // The range bin of a view position (range_edges_m, from the view's centre).
  const auto rangeBin = [&](double u, double v) {
    const double r_m = std::hypot(u - centre, v - centre) * options_.metres_per_pixel;
    size_t b = 0;
    while (b < options_.range_edges_m.size() && r_m >= options_.range_edges_m[b]) ++b;
    return b;
  };
  for (int v = 1; v + 1 < n; ++v) {
    const uint8_t* t = truth.ptr<uint8_t>(v);
    const uint8_t* s = segmented.ptr<uint8_t>(v);
    for (int u = 1; u + 1 < n; ++u) {
      if (t[u] != kMaskFree || s[u] == kMaskUnobserved) continue;
      const uint8_t* up = t - truth.step[0];
      const uint8_t* down = t + truth.step[0];
      const bool edge = t[u - 1] == kMaskObstacle || t[u + 1] == kMaskObstacle || up[u] == kMaskObstacle ||
                        down[u] == kMaskObstacle;
      if (!edge) continue;
      bool near_unobserved = false;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du)
          near_unobserved |= truth.at<uint8_t>(v + dv, u + du) == kMaskUnobserved;
      if (near_unobserved) continue;
      ++boundary_pixels_;
      const double disp = s[u] == kMaskObstacle ? to_seg_free.at<float>(v, u)
                                                : 1.0 - to_seg_obstacle.at<float>(v, u);
      if (std::abs(disp) > cap) {
        ++gross_;
        continue;
      }
      d.at<float>(v, u) = static_cast<float>(disp);
      displacements_.push_back(static_cast<float>(disp));
      const size_t ring = rangeBin(u, v);
      by_range_[ring].push_back(static_cast<float>(disp));
      ring_n_[ring] += 1;
      ring_s_[ring] += disp;
      ring_ss_[ring] += disp * disp;
      ring_abs_[ring] += std::abs(disp);
    }
  }
  // Spatial pairs: from each boundary pixel along four directions (each pair once), the first
  // boundary pixel in the 3 x 3 around the point at that distance.
  static const double kDirs[4][2] = {{1, 0}, {0.70710678, 0.70710678}, {0, 1}, {-0.70710678, 0.70710678}};
  for (int v = 0; v < n; ++v) {
    const float* dv_row = d.ptr<float>(v);
    for (int u = 0; u < n; ++u) {
      const float a = dv_row[u];
      if (std::isnan(a)) continue;
      for (size_t k = 0; k < options_.correlation_distances_px.size(); ++k) {
        const int dist = options_.correlation_distances_px[k];
        for (const auto& dir : kDirs) {
          const int cu = u + static_cast<int>(std::lround(dist * dir[0]));
          const int cv = v + static_cast<int>(std::lround(dist * dir[1]));
          float b = kNaN;
          for (int oy = -1; oy <= 1 && std::isnan(b); ++oy)
            for (int ox = -1; ox <= 1 && std::isnan(b); ++ox) {
              const int x = cu + ox, y = cv + oy;
              if (x >= 0 && y >= 0 && x < n && y < n) b = d.at<float>(y, x);
            }
          if (!std::isnan(b)) spatial_[k].add(a, b);
        }
      }
    }
  }
  // Temporal pairs: the same view pixel in an earlier frame.
  for (size_t k = 0; k < options_.lags_frames.size(); ++k) {
    const int lag = options_.lags_frames[k];
    if (lag <= 0 || frame < static_cast<uint64_t>(lag)) continue;
    const auto it = recent_.find(frame - lag);
    if (it == recent_.end()) continue;
    for (int v = 0; v < n; ++v) {
      const float* now = d.ptr<float>(v);
      const float* then = it->second.ptr<float>(v);
      for (int u = 0; u < n; ++u)
        if (!std::isnan(now[u]) && !std::isnan(then[u])) temporal_[k].add(then[u], now[u]);
    }
  }
  int max_lag = 0;
  for (int lag : options_.lags_frames) max_lag = std::max(max_lag, lag);
  recent_[frame] = d;
  while (!recent_.empty() && recent_.begin()->first + max_lag < frame) recent_.erase(recent_.begin());

  // False obstacles: the segmenter's obstacle pixels in free space farther than the cap from
  // every labelled obstacle, as 8-connected components.
  const cv::Mat deep_free = truth_free & (to_truth_obstacle > cap);
  deep_free_area_ += cv::countNonZero(deep_free);
  const cv::Mat invented = deep_free & seg_obstacle;
  const size_t bins = options_.range_edges_m.size() + 1;
  if (false_count_by_range_.empty()) {
    false_count_by_range_.assign(bins, 0.0);
    false_area_by_range_.assign(bins, 0.0);
    deep_free_by_range_.assign(bins, 0.0);
  }
  for (int v = 0; v < n; ++v) {
    const uint8_t* f = deep_free.ptr<uint8_t>(v);
    const uint8_t* i = invented.ptr<uint8_t>(v);
    for (int u = 0; u < n; ++u) {
      if (!f[u]) continue;
      const size_t b = rangeBin(u, v);
      deep_free_by_range_[b] += 1;
      if (i[u]) false_area_by_range_[b] += 1;
    }
  }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(invented, labels, stats, centroids, 8, CV_32S);
  for (int c = 1; c < count; ++c) {
    const int area = stats.at<int>(c, cv::CC_STAT_AREA);
    false_area_ += area;
    if (area < options_.min_false_obstacle_area_px) continue;
    ++false_count_;
    false_radii_.push_back(static_cast<float>(std::sqrt(area / M_PI)));
    const double cu = centroids.at<double>(c, 0), cv = centroids.at<double>(c, 1);
    false_count_by_range_[rangeBin(cu, cv)] += 1;
    false_range_sum_m_ += std::hypot(cu - centre, cv - centre) * options_.metres_per_pixel;
  }

  // Missed obstacles: labelled components, their thickness and the share called free.
  const int objects = cv::connectedComponentsWithStats(truth_obstacle, labels, stats, centroids, 8, CV_32S);
  std::vector<float> deepest(objects, 0.0f);
  std::vector<int> freed(objects, 0);
  for (int v = 0; v < n; ++v) {
    const int* l = labels.ptr<int>(v);
    const float* in = inside_truth_obstacle.ptr<float>(v);
    const uint8_t* s = segmented.ptr<uint8_t>(v);
    for (int u = 0; u < n; ++u) {
      if (!l[u]) continue;
      deepest[l[u]] = std::max(deepest[l[u]], in[u]);
      if (s[u] == kMaskFree) ++freed[l[u]];
    }
  }
  for (int c = 1; c < objects; ++c) {
    const int area = stats.at<int>(c, cv::CC_STAT_AREA);
    const double thickness = 2.0 * deepest[c] - 1.0;
    size_t bin = 0;
    while (bin < options_.thickness_edges_px.size() && thickness > options_.thickness_edges_px[bin]) ++bin;
    ++objects_[bin];
    if (2 * freed[c] >= area) ++objects_missed_[bin];
    obstacle_area_ += area;
    obstacle_missed_ += freed[c];
  }

  // Per class.
  for (const auto& [id, m] : class_masks) {
    VILIVO_CHECK(m.type() == CV_8UC1 && m.size() == truth.size());
    const cv::Mat of_class = (m != 0) & truth_obstacle;
    class_pixels_[id] += cv::countNonZero(of_class);
    class_missed_[id] += cv::countNonZero(of_class & seg_free);
  }
}

void SegmentationErrorMeter::merge(const SegmentationErrorMeter& o) {
  VILIVO_CHECK_MSG(o.options_.correlation_distances_px == options_.correlation_distances_px &&
                       o.options_.lags_frames == options_.lags_frames &&
                       o.options_.thickness_edges_px == options_.thickness_edges_px &&
                       o.options_.boundary_cap_px == options_.boundary_cap_px,
                   "segmentation errors: merging meters of different options");
  frames_ += o.frames_;
  boundary_pixels_ += o.boundary_pixels_;
  gross_ += o.gross_;
  iou_sum_ += o.iou_sum_;
  displacements_.insert(displacements_.end(), o.displacements_.begin(), o.displacements_.end());
  for (size_t r = 0; r < by_range_.size(); ++r)
    by_range_[r].insert(by_range_[r].end(), o.by_range_[r].begin(), o.by_range_[r].end());
  for (size_t r = 0; r < ring_n_.size(); ++r) {
    ring_n_[r] += o.ring_n_[r];
    ring_s_[r] += o.ring_s_[r];
    ring_ss_[r] += o.ring_ss_[r];
    ring_abs_[r] += o.ring_abs_[r];
  }
  const auto pool = [](std::vector<Moments>& a, const std::vector<Moments>& b) {
    for (size_t k = 0; k < a.size(); ++k) {
      a[k].n += b[k].n;
      a[k].sx += b[k].sx;
      a[k].sy += b[k].sy;
      a[k].sxx += b[k].sxx;
      a[k].syy += b[k].syy;
      a[k].sxy += b[k].sxy;
    }
  };
  pool(spatial_, o.spatial_);
  pool(temporal_, o.temporal_);
  false_count_ += o.false_count_;
  false_radii_.insert(false_radii_.end(), o.false_radii_.begin(), o.false_radii_.end());
  false_area_ += o.false_area_;
  false_range_sum_m_ += o.false_range_sum_m_;
  if (false_count_by_range_.empty()) {
    false_count_by_range_ = o.false_count_by_range_;
    false_area_by_range_ = o.false_area_by_range_;
    deep_free_by_range_ = o.deep_free_by_range_;
  } else {
    for (size_t b = 0; b < o.false_count_by_range_.size(); ++b) {
      false_count_by_range_[b] += o.false_count_by_range_[b];
      false_area_by_range_[b] += o.false_area_by_range_[b];
      deep_free_by_range_[b] += o.deep_free_by_range_[b];
    }
  }
  deep_free_area_ += o.deep_free_area_;
  for (size_t b = 0; b < objects_.size(); ++b) {
    objects_[b] += o.objects_[b];
    objects_missed_[b] += o.objects_missed_[b];
  }
  obstacle_area_ += o.obstacle_area_;
  obstacle_missed_ += o.obstacle_missed_;
  for (const auto& [id, px] : o.class_pixels_) class_pixels_[id] += px;
  for (const auto& [id, px] : o.class_missed_) class_missed_[id] += px;
}

SegmentationErrors SegmentationErrorMeter::result() const {
  SegmentationErrors e;
  e.frames = frames_;
  e.iou_mean = frames_ ? iou_sum_ / frames_ : 0.0;
  e.boundary_pixels = boundary_pixels_;
  e.gross_fraction = boundary_pixels_ ? static_cast<double>(gross_) / boundary_pixels_ : 0.0;
  double s = 0, ss = 0;
  for (float x : displacements_) {
    s += x;
    ss += static_cast<double>(x) * x;
  }
  const double m = displacements_.size();
  if (m > 0) {
    e.displacement_mean_px = s / m;
    e.displacement_std_px = std::sqrt(std::max(0.0, ss / m - (s / m) * (s / m)));
  }
  const double qs[5] = {0.05, 0.25, 0.5, 0.75, 0.95};
  for (int i = 0; i < 5; ++i) e.displacement_quantiles_px[i] = quantile(displacements_, qs[i]);
  e.displacement_spread_px = (quantile(displacements_, 0.75) - quantile(displacements_, 0.25)) / 1.349;
  for (size_t r = 0; r < ring_n_.size(); ++r) {
    e.displacement_std_by_range_px.push_back(
        ring_n_[r] > 1 ? std::sqrt(std::max(0.0, ring_ss_[r] / ring_n_[r] - std::pow(ring_s_[r] / ring_n_[r], 2)))
                       : std::numeric_limits<double>::quiet_NaN());
    e.displacement_abs_by_range_px.push_back(ring_n_[r] > 0 ? ring_abs_[r] / ring_n_[r]
                                                            : std::numeric_limits<double>::quiet_NaN());
    e.displacement_mean_by_range_px.push_back(ring_n_[r] > 0 ? ring_s_[r] / ring_n_[r]
                                                             : std::numeric_limits<double>::quiet_NaN());
    e.displacement_spread_by_range_px.push_back(
        by_range_[r].size() > 1 ? (quantile(by_range_[r], 0.75) - quantile(by_range_[r], 0.25)) / 1.349
                                : std::numeric_limits<double>::quiet_NaN());
    e.displacement_pixels_by_range.push_back(static_cast<size_t>(ring_n_[r]));
  }
  for (const Moments& mo : spatial_) {
    e.spatial_correlation.push_back(mo.correlation());
    e.spatial_pairs.push_back(static_cast<size_t>(mo.n));
  }
  for (const Moments& mo : temporal_) {
    e.temporal_correlation.push_back(mo.correlation());
    e.temporal_pairs.push_back(static_cast<size_t>(mo.n));
  }
  e.false_obstacles_per_frame = frames_ ? static_cast<double>(false_count_) / frames_ : 0.0;
  e.false_obstacle_radius_px = quantile(false_radii_, 0.5);
  double area = 0.0;
  for (float r : false_radii_) area += M_PI * static_cast<double>(r) * r;
  e.false_obstacle_mean_radius_px = false_radii_.empty() ? 0.0 : std::sqrt(area / false_radii_.size() / M_PI);
  e.false_obstacle_area_fraction = deep_free_area_ > 0 ? false_area_ / deep_free_area_ : 0.0;
  e.false_obstacle_mean_range_m = false_count_ ? false_range_sum_m_ / false_count_ : 0.0;
  for (size_t b = 0; b < false_count_by_range_.size(); ++b) {
    e.false_obstacles_per_frame_by_range.push_back(frames_ ? false_count_by_range_[b] / frames_ : 0.0);
    e.false_obstacle_area_fraction_by_range.push_back(
        deep_free_by_range_[b] > 0 ? false_area_by_range_[b] / deep_free_by_range_[b] : 0.0);
  }
  e.objects = objects_;
  e.objects_missed = objects_missed_;
  e.missed_area_fraction = obstacle_area_ > 0 ? obstacle_missed_ / obstacle_area_ : 0.0;
  e.class_pixels = class_pixels_;
  for (const auto& [id, px] : class_pixels_)
    e.class_missed_fraction[id] = px ? static_cast<double>(class_missed_.at(id)) / px : 0.0;
  return e;
}

namespace {

nlohmann::json finiteOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

std::string edgeName(const std::vector<double>& edges, size_t b) {
  std::ostringstream s;
  if (edges.empty()) s << "all";
  else if (b == 0) s << "<= " << edges[0];
  else if (b < edges.size()) s << edges[b - 1] << "-" << edges[b];
  else s << "> " << edges.back();
  return s.str();
}

}  // namespace

std::string segmentationErrorsJson(const SegmentationErrors& e, const SegmentationErrorOptions& o) {
  nlohmann::json j;
  j["frames"] = e.frames;
  j["iou_mean"] = e.iou_mean;
  j["boundary_cap_px"] = o.boundary_cap_px;
  j["boundary_pixels"] = e.boundary_pixels;
  j["gross_fraction"] = e.gross_fraction;
  j["displacement_mean_px"] = e.displacement_mean_px;
  j["displacement_std_px"] = e.displacement_std_px;
  j["displacement_spread_px"] = e.displacement_spread_px;
  j["displacement_quantiles_px"] = {{"p05", e.displacement_quantiles_px[0]}, {"p25", e.displacement_quantiles_px[1]},
                                    {"p50", e.displacement_quantiles_px[2]}, {"p75", e.displacement_quantiles_px[3]},
                                    {"p95", e.displacement_quantiles_px[4]}};
  for (size_t r = 0; r < e.displacement_std_by_range_px.size(); ++r)
    j["displacement_std_by_range"].push_back({{"range_m", edgeName(o.range_edges_m, r)},
                                              {"abs_px", finiteOrNull(e.displacement_abs_by_range_px[r])},
                                              {"mean_px", finiteOrNull(e.displacement_mean_by_range_px[r])},
                                              {"std_px", finiteOrNull(e.displacement_std_by_range_px[r])},
                                              {"spread_px", finiteOrNull(e.displacement_spread_by_range_px[r])},
                                              {"pixels", e.displacement_pixels_by_range[r]}});
  for (size_t k = 0; k < e.spatial_correlation.size(); ++k)
    j["spatial_correlation"].push_back({{"distance_px", o.correlation_distances_px[k]},
                                        {"correlation", finiteOrNull(e.spatial_correlation[k])},
                                        {"pairs", e.spatial_pairs[k]}});
  for (size_t k = 0; k < e.temporal_correlation.size(); ++k)
    j["temporal_correlation"].push_back({{"lag_frames", o.lags_frames[k]},
                                         {"correlation", finiteOrNull(e.temporal_correlation[k])},
                                         {"pairs", e.temporal_pairs[k]}});
  j["false_obstacles_per_frame"] = e.false_obstacles_per_frame;
  j["false_obstacle_radius_px"] = e.false_obstacle_radius_px;
  j["false_obstacle_mean_radius_px"] = e.false_obstacle_mean_radius_px;
  j["false_obstacle_mean_range_m"] = e.false_obstacle_mean_range_m;
  j["false_obstacle_area_fraction"] = e.false_obstacle_area_fraction;
  for (size_t b = 0; b < e.false_obstacles_per_frame_by_range.size(); ++b)
    j["false_obstacles_by_range"].push_back({{"range_m", edgeName(o.range_edges_m, b)},
                                             {"per_frame", e.false_obstacles_per_frame_by_range[b]},
                                             {"area_fraction", e.false_obstacle_area_fraction_by_range[b]}});
  for (size_t b = 0; b < e.objects.size(); ++b)
    j["missed_objects"].push_back({{"thickness_px", edgeName(o.thickness_edges_px, b)},
                                   {"objects", e.objects[b]},
                                   {"missed", e.objects_missed[b]}});
  j["missed_area_fraction"] = e.missed_area_fraction;
  for (const auto& [id, px] : e.class_pixels)
    j["classes"].push_back({{"class", id}, {"pixels", px}, {"missed_fraction", e.class_missed_fraction.at(id)}});
  return j.dump(2) + "\n";
}

std::string segmentationErrorsTable(const std::vector<std::pair<std::string, SegmentationErrors>>& columns,
                                    const SegmentationErrorOptions& o) {
  std::ostringstream t;
  t << "| statistic |";
  for (const auto& c : columns) t << " " << c.first << " |";
  t << "\n|---|";
  for (size_t i = 0; i < columns.size(); ++i) t << "---|";
  t << "\n";
  const auto row = [&](const std::string& name, const auto& get, const char* format) {
    t << "| " << name << " |";
    for (const auto& c : columns) {
      const double x = get(c.second);
      char buf[32];
      if (std::isfinite(x)) std::snprintf(buf, sizeof buf, format, x);
      else std::snprintf(buf, sizeof buf, "-");
      t << " " << buf << " |";
    }
    t << "\n";
  };
  row("IoU against the labels", [](const SegmentationErrors& e) { return e.iou_mean; }, "%.3f");
  row("boundary displacement mean (px)", [](const SegmentationErrors& e) { return e.displacement_mean_px; }, "%.2f");
  row("boundary displacement std (px)", [](const SegmentationErrors& e) { return e.displacement_std_px; }, "%.2f");
  row("boundary displacement spread, IQR / 1.349 (px)",
      [](const SegmentationErrors& e) { return e.displacement_spread_px; }, "%.2f");
  const char* qn[5] = {"5 %", "25 %", "50 %", "75 %", "95 %"};
  for (int i = 0; i < 5; ++i)
    row(std::string("displacement ") + qn[i] + " (px)",
        [i](const SegmentationErrors& e) { return e.displacement_quantiles_px[i]; }, "%.2f");
  for (size_t r = 0; r <= o.range_edges_m.size(); ++r)
    row("mean absolute displacement at " + edgeName(o.range_edges_m, r) + " m (px)",
        [r](const SegmentationErrors& e) {
          return r < e.displacement_abs_by_range_px.size() ? e.displacement_abs_by_range_px[r] : NAN;
        },
        "%.2f");
  for (size_t r = 0; r <= o.range_edges_m.size(); ++r)
    row("displacement mean at " + edgeName(o.range_edges_m, r) + " m (px)",
        [r](const SegmentationErrors& e) {
          return r < e.displacement_mean_by_range_px.size() ? e.displacement_mean_by_range_px[r] : NAN;
        },
        "%.2f");
  for (size_t r = 0; r <= o.range_edges_m.size(); ++r)
    row("displacement spread at " + edgeName(o.range_edges_m, r) + " m (px)",
        [r](const SegmentationErrors& e) {
          return r < e.displacement_spread_by_range_px.size() ? e.displacement_spread_by_range_px[r] : NAN;
        },
        "%.2f");
  for (size_t r = 0; r <= o.range_edges_m.size(); ++r)
    row("displacement std at " + edgeName(o.range_edges_m, r) + " m (px)",
        [r](const SegmentationErrors& e) {
          return r < e.displacement_std_by_range_px.size() ? e.displacement_std_by_range_px[r] : NAN;
        },
        "%.2f");
  row("gross boundary errors (share beyond the cap)", [](const SegmentationErrors& e) { return e.gross_fraction; }, "%.4f");
  for (size_t k = 0; k < o.correlation_distances_px.size(); ++k)
    row("spatial correlation at " + std::to_string(o.correlation_distances_px[k]) + " px",
        [k](const SegmentationErrors& e) { return k < e.spatial_correlation.size() ? e.spatial_correlation[k] : NAN; },
        "%.3f");
  for (size_t k = 0; k < o.lags_frames.size(); ++k)
    row("temporal correlation at " + std::to_string(o.lags_frames[k]) + " frames",
        [k](const SegmentationErrors& e) { return k < e.temporal_correlation.size() ? e.temporal_correlation[k] : NAN; },
        "%.3f");
  row("false obstacles per frame", [](const SegmentationErrors& e) { return e.false_obstacles_per_frame; }, "%.3f");
  row("false obstacle radius, median (px)", [](const SegmentationErrors& e) { return e.false_obstacle_radius_px; },
      "%.2f");
  row("false obstacle radius of the mean area (px)",
      [](const SegmentationErrors& e) { return e.false_obstacle_mean_radius_px; }, "%.2f");
  row("false obstacle mean range (m)", [](const SegmentationErrors& e) { return e.false_obstacle_mean_range_m; },
      "%.2f");
  row("false obstacle area share", [](const SegmentationErrors& e) { return e.false_obstacle_area_fraction; }, "%.5f");
  for (size_t r = 0; r <= o.range_edges_m.size(); ++r)
    row("false obstacles per frame at " + edgeName(o.range_edges_m, r) + " m",
        [r](const SegmentationErrors& e) {
          return r < e.false_obstacles_per_frame_by_range.size() ? e.false_obstacles_per_frame_by_range[r] : NAN;
        },
        "%.3f");
  for (size_t r = 0; r <= o.range_edges_m.size(); ++r)
    row("false obstacle area share at " + edgeName(o.range_edges_m, r) + " m",
        [r](const SegmentationErrors& e) {
          return r < e.false_obstacle_area_fraction_by_range.size() ? e.false_obstacle_area_fraction_by_range[r] : NAN;
        },
        "%.5f");
  for (size_t b = 0; b <= o.thickness_edges_px.size(); ++b)
    row("missed objects, thickness " + edgeName(o.thickness_edges_px, b) + " px",
        [b](const SegmentationErrors& e) {
          return b < e.objects.size() && e.objects[b] ? static_cast<double>(e.objects_missed[b]) / e.objects[b] : NAN;
        },
        "%.3f");
  row("obstacle area called free", [](const SegmentationErrors& e) { return e.missed_area_fraction; }, "%.4f");
  return t.str();
}

}  // namespace vilivo::eval
