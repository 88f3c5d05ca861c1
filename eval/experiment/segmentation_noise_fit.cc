#include "eval/experiment/segmentation_noise_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "eval/experiment/scenario_noise.h"
#include "vilivo/core/error.h"
#include "vilivo/frontend/noisy_segmenter.h"

namespace vilivo::eval {

namespace {

// NoisySegmenter wants a base; the fit calls corrupt() on masks it already has.
class NoBase final : public FreeSpaceSegmenter {
 public:
  std::string name() const override { return "none"; }
  cv::Mat segment(const SegmentationInput&) const override { return {}; }
};

// Where a decreasing curve y(x) (sampled at xs, NaN: no data) first falls to `level`, by linear
// interpolation in log x; NaN when it never does.
double crossing(const std::vector<int>& xs, const std::vector<double>& ys, double level) {
  for (size_t k = 0; k + 1 < xs.size(); ++k) {
    const double y0 = ys[k], y1 = ys[k + 1];
    if (!std::isfinite(y0) || !std::isfinite(y1)) continue;
    if (y0 >= level && y1 < level) {
      const double t = (y0 - level) / (y0 - y1);
      return std::exp(std::log(xs[k]) + t * (std::log(xs[k + 1]) - std::log(xs[k])));
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// A line a + b log(r / 5 m) through log mean |d| over the range bins that both sets fill; each bin
// at its middle (the open last bin half a metre beyond its edge).
struct RangeLine {
  double a = 0, b = 0;
  bool ok = false;
};

std::pair<RangeLine, RangeLine> rangeLines(const SegmentationErrors& t, const SegmentationErrors& m,
                                           const SegmentationErrorOptions& o) {
  std::vector<double> x, yt, ym;
  const size_t bins = o.range_edges_m.size() + 1;
  for (size_t r = 1; r < bins; ++r) {
    if (r >= t.displacement_abs_by_range_px.size() || r >= m.displacement_abs_by_range_px.size()) break;
    if (t.displacement_pixels_by_range[r] < 500 || m.displacement_pixels_by_range[r] < 500) continue;
    const double st = t.displacement_abs_by_range_px[r], sm = m.displacement_abs_by_range_px[r];
    if (!(st > 0) || !(sm > 0)) continue;
    const double mid = r < o.range_edges_m.size() ? 0.5 * (o.range_edges_m[r - 1] + o.range_edges_m[r])
                                                  : o.range_edges_m.back() + 0.5;
    x.push_back(std::log(mid / 5.0));
    yt.push_back(std::log(st));
    ym.push_back(std::log(sm));
  }
  const auto fit = [&](const std::vector<double>& y) {
    RangeLine l;
    const double n = x.size();
    if (n < 2) return l;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      sx += x[i];
      sy += y[i];
      sxx += x[i] * x[i];
      sxy += x[i] * y[i];
    }
    const double den = n * sxx - sx * sx;
    if (!(std::abs(den) > 1e-12)) return l;
    l.b = (n * sxy - sx * sy) / den;
    l.a = (sy - l.b * sx) / n;
    l.ok = true;
    return l;
  };
  return {fit(yt), fit(ym)};
}

// The missed share of the objects in the thickness bins that lie within [lo_px, hi_px] (the open
// last bin's upper edge is infinite); NaN without objects there.
double missedRate(const SegmentationErrors& e, const SegmentationErrorOptions& o, double lo_px, double hi_px) {
  size_t n = 0, missed = 0;
  for (size_t b = 0; b < e.objects.size(); ++b) {
    const double lower = b == 0 ? 0.0 : o.thickness_edges_px[b - 1];
    const double upper = b < o.thickness_edges_px.size() ? o.thickness_edges_px[b] : INFINITY;
    if (lower + 1e-9 < lo_px || upper > hi_px + 1e-9) continue;
    n += e.objects[b];
    missed += e.objects_missed[b];
  }
  return n ? static_cast<double>(missed) / n : std::numeric_limits<double>::quiet_NaN();
}

// The flicker parameter as the share of the displacement's variance that is new every frame
// (frontEndNoise: flicker std = 0.375 flicker x the slow field's), and back.
double flickerShare(double flicker) {
  const double r2 = std::pow(0.375 * flicker, 2);
  return r2 / (1.0 + r2);
}
double flickerFromShare(double share) {
  share = std::clamp(share, 0.0, 0.99);
  return std::sqrt(share / (1.0 - share)) / 0.375;
}

std::string describe(const sim::SegmentationNoise& n) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "displacement %.3f px, exponent %.3f, correlation %.2f px, flicker %.3f, period %d, static %.3f, "
                "erosion limit %.3f, blobs %.3f, radius %.2f px, range exponent %.2f, thin %.1f px missed %.3f",
                n.boundary_displacement_px, n.boundary_range_exponent, n.boundary_correlation_px, n.flicker,
                n.boundary_period_frames, n.boundary_static_share, n.boundary_erosion_limit, n.false_obstacle_blobs, n.blob_radius_px, n.blob_range_exponent, n.missed_thin_width_px,
                n.missed_thin_probability);
  return buf;
}

}  // namespace

SegmentationErrors modelErrors(const sim::SegmentationNoise& noise, uint64_t seed,
                               const std::vector<TruthMasks>& sequences, const SegmentationErrorOptions& options) {
  const NoBase base;
  const NoisySegmenter model(base, frontEndNoise(noise, seed));
  SegmentationErrorMeter all(options);
  for (const TruthMasks& masks : sequences) {
    SegmentationErrorMeter one(options);
    for (const auto& [frame, truth] : masks) one.add(frame, truth, model.corrupt(truth, frame));
    all.merge(one);
  }
  return all.result();
}

SegmentationNoiseFit fitSegmentationNoise(const SegmentationErrors& target, const std::vector<TruthMasks>& sequences,
                                          const sim::SegmentationNoise& start, uint64_t seed, int rounds,
                                          const SegmentationErrorOptions& o) {
  VILIVO_CHECK_MSG(rounds >= 0, "noise fit: rounds must be >= 0");
  SegmentationNoiseFit fit;
  sim::SegmentationNoise n = start;
  n.given = true;
  n.preset.clear();
  // A parameter at 0 would never move by ratios: start each from a small value.
  n.boundary_displacement_px = std::max(n.boundary_displacement_px, 0.5);
  n.boundary_correlation_px = std::max(n.boundary_correlation_px, 4.0);
  n.flicker = std::max(n.flicker, 0.2);
  n.false_obstacle_blobs = std::max(n.false_obstacle_blobs, 0.2);
  n.blob_radius_px = std::max(n.blob_radius_px, 2.0);
  n.missed_thin_width_px = std::max(n.missed_thin_width_px, 1.0);
  SegmentationErrors m = modelErrors(n, seed, sequences, o);
  for (int round = 0; round < rounds; ++round) {
    // The first rounds take the whole step, the later ones half of it (in log for the ratios):
    // the spread's level and slope trade off against each other and would oscillate.
    const double step = round < 2 ? 1.0 : 0.5;
    const auto scaled = [step](double x, double ratio) { return x * std::pow(ratio, step); };
    // Spread and its growth with range.
    const auto [lt, lm] = rangeLines(target, m, o);
    if (lt.ok && lm.ok) {
      n.boundary_displacement_px = std::clamp(scaled(n.boundary_displacement_px, std::exp(lt.a - lm.a)), 0.05, 100.0);
      n.boundary_range_exponent = std::clamp(n.boundary_range_exponent + step * (lt.b - lm.b), 0.0, 4.0);
    } else if (m.displacement_spread_px > 0) {
      n.boundary_displacement_px =
          std::clamp(scaled(n.boundary_displacement_px, target.displacement_spread_px / m.displacement_spread_px), 0.05, 100.0);
    }
    // Spatial correlation length.
    const double xt = crossing(o.correlation_distances_px, target.spatial_correlation, 0.5);
    const double xm = crossing(o.correlation_distances_px, m.spatial_correlation, 0.5);
    if (std::isfinite(xt) && std::isfinite(xm))
      n.boundary_correlation_px = std::clamp(scaled(n.boundary_correlation_px, xt / xm), 2.0, 200.0);
    // Temporal: the flicker's share from the lag-1 decorrelation, the period from the half-life.
    const size_t lag1 = std::find(o.lags_frames.begin(), o.lags_frames.end(), 1) - o.lags_frames.begin();
    if (lag1 < o.lags_frames.size() && std::isfinite(target.temporal_correlation[lag1]) &&
        std::isfinite(m.temporal_correlation[lag1])) {
      const double dt = 1.0 - target.temporal_correlation[lag1], dm = 1.0 - m.temporal_correlation[lag1];
      if (dm > 1e-6) n.flicker = std::clamp(flickerFromShare(scaled(flickerShare(n.flicker), dt / dm)), 0.0, 1.0);
      const double ht = crossing(o.lags_frames, target.temporal_correlation, 0.5 * target.temporal_correlation[lag1]);
      const double hm = crossing(o.lags_frames, m.temporal_correlation, 0.5 * m.temporal_correlation[lag1]);
      // The static share from the correlation left at the longest lag, relative to lag 1's.
      const size_t last = o.lags_frames.size() - 1;
      if (last != lag1 && std::isfinite(target.temporal_correlation[last]) && std::isfinite(m.temporal_correlation[last]))
        n.boundary_static_share = std::clamp(
            n.boundary_static_share + step * (target.temporal_correlation[last] / target.temporal_correlation[lag1] -
                                              m.temporal_correlation[last] / m.temporal_correlation[lag1]),
            0.0, 0.95);
      if (std::isfinite(ht) && std::isfinite(hm))
        n.boundary_period_frames =
            std::clamp(static_cast<int>(std::lround(scaled(n.boundary_period_frames, ht / hm))), 1, 100000);
    }
    // False obstacles.
    if (m.false_obstacles_per_frame > 0)
      n.false_obstacle_blobs =
          std::clamp(scaled(n.false_obstacle_blobs, target.false_obstacles_per_frame / m.false_obstacles_per_frame), 0.0, 50.0);
    if (m.false_obstacle_mean_radius_px > 0 && target.false_obstacle_mean_radius_px > 0)
      n.blob_radius_px = std::clamp(
          scaled(n.blob_radius_px, target.false_obstacle_mean_radius_px / m.false_obstacle_mean_radius_px), 1.0, 30.0);
    // Where the blobs land: the exponent by the mean range of the false obstacles (about 2 per
    // metre of mismatch, measured on the committed scenes' masks).
    if (m.false_obstacles_per_frame > 0 && target.false_obstacles_per_frame > 0)
      n.blob_range_exponent = std::clamp(
          n.blob_range_exponent + step * 2.0 * (target.false_obstacle_mean_range_m - m.false_obstacle_mean_range_m),
          0.0, 16.0);
    // The erosion limit from the missed share of objects thicker than the thin ones (which only
    // erosion takes away in the model): a square-root step, the share reacts steeply.
    // Thicker than the thin ones, up to the last finite edge (16 px).
    const double et = missedRate(target, o, n.missed_thin_width_px, o.thickness_edges_px.back());
    const double em = missedRate(m, o, n.missed_thin_width_px, o.thickness_edges_px.back());
    if (std::isfinite(et) && std::isfinite(em) && em > 0)
      n.boundary_erosion_limit = std::clamp(scaled(n.boundary_erosion_limit, std::sqrt(std::max(et, 1e-3) / em)), 0.05, 1.0);
    // Missed thin objects: the model misses q + (1 - q) m0 of them, m0 from the displacement.
    const double rt = missedRate(target, o, 0.0, n.missed_thin_width_px);
    const double rm = missedRate(m, o, 0.0, n.missed_thin_width_px);
    if (std::isfinite(rt) && std::isfinite(rm)) {
      const double q = n.missed_thin_probability;
      const double m0 = q < 1.0 ? std::clamp((rm - q) / (1.0 - q), 0.0, 0.99) : 0.0;
      n.missed_thin_probability = std::clamp((rt - m0) / (1.0 - m0), 0.0, 1.0);
    }
    m = modelErrors(n, seed, sequences, o);
    fit.rounds.push_back(describe(n));
  }
  fit.noise = n;
  fit.model = m;
  return fit;
}

std::string segmentationNoiseYaml(const sim::SegmentationNoise& n) {
  std::ostringstream s;
  char buf[128];
  const auto line = [&](const char* key, double v, const char* format) {
    std::snprintf(buf, sizeof buf, format, v);
    s << "  " << key << ": " << buf << "\n";
  };
  s << "segmentation_noise:\n";
  line("boundary_displacement_px", n.boundary_displacement_px, "%.2f");
  line("boundary_range_exponent", n.boundary_range_exponent, "%.2f");
  line("boundary_correlation_px", n.boundary_correlation_px, "%.1f");
  line("boundary_period_frames", n.boundary_period_frames, "%.0f");
  line("boundary_static_share", n.boundary_static_share, "%.2f");
  line("boundary_erosion_limit", n.boundary_erosion_limit, "%.2f");
  line("flicker", n.flicker, "%.2f");
  line("false_obstacle_blobs", n.false_obstacle_blobs, "%.2f");
  line("blob_radius_px", n.blob_radius_px, "%.2f");
  line("blob_range_exponent", n.blob_range_exponent, "%.2f");
  line("missed_thin_width_px", n.missed_thin_width_px, "%.1f");
  line("missed_thin_probability", n.missed_thin_probability, "%.2f");
  return s.str();
}

}  // namespace vilivo::eval
