// Synthetic scans of a known room, for the scan matcher's tests and benchmark: what a virtual
// LiDAR sees in a garage bay (walls, a pillar, a parked car), one ray a degree.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "vilivo/core/counter_rng.h"
#include "vilivo/core/se2.h"
#include "vilivo/frontend/laser_scan.h"

namespace vilivo::testing {

struct Segment {
  Eigen::Vector2d a, b;
};

// The scan of line segments seen from `T_W_S` (the scan frame in the world): one ray a degree,
// the nearest hit kept, with Gaussian range noise of `noise` (m) keyed by `seed`; rays beyond 7.6 m
// (the surround view's reach) are invalid.
inline LaserScan segmentScan(const SE2& T_W_S, const std::vector<Segment>& segs, double noise = 0.0,
                             uint64_t seed = 0) {
  LaserScan s;
  for (int i = 0; i < 360; ++i) {
    const double th = -M_PI + (i + 0.5) * M_PI / 180.0;
    const Eigen::Vector2d o = T_W_S.translation();
    const Eigen::Vector2d d = T_W_S.rotation() * Eigen::Vector2d(std::cos(th), std::sin(th));
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& g : segs) {
      const Eigen::Vector2d e = g.b - g.a;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const Eigen::Vector2d w = g.a - o;
      const double t = (w.x() * e.y() - w.y() * e.x()) / den;
      const double u = (w.x() * d.y() - w.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
    }
    if (noise > 0 && std::isfinite(best)) best += noise * CounterRng(seed, RandomStream::kSegmentationNoise, 0, 0, i).normal();
    s.theta.push_back(th);
    const bool ok = best < 7.6;
    s.range.push_back(ok ? best : std::nan(""));
    s.valid.push_back(ok ? 1 : 0);
  }
  return s;
}

// The scan of a room: walls of a 14 m x 10 m room, a pillar and a parked car.
inline LaserScan roomScan(const SE2& T_W_S, double noise = 0.0, uint64_t seed = 0) {
  static const std::vector<Segment> segs = {
      {{-6, -4}, {8, -4}}, {{8, -4}, {8, 6}}, {{8, 6}, {-6, 6}}, {{-6, 6}, {-6, -4}},
      // a pillar
      {{3.5, -2.6}, {4.1, -2.6}}, {{4.1, -2.6}, {4.1, -2.0}}, {{4.1, -2.0}, {3.5, -2.0}}, {{3.5, -2.0}, {3.5, -2.6}},
      // a car
      {{-3, -2.5}, {-1, -2.5}}, {{-1, -2.5}, {-1, -0.7}}, {{-1, -0.7}, {-3, -0.7}}, {{-3, -0.7}, {-3, -2.5}},
  };
  return segmentScan(T_W_S, segs, noise, seed);
}

// The scan of a corridor: two parallel walls 3 m apart, far longer than the scan reaches.
inline LaserScan corridorScan(const SE2& T_W_S) {
  return segmentScan(T_W_S, {{{-100, 1.5}, {100, 1.5}}, {{-100, -1.5}, {100, -1.5}}});
}

}  // namespace vilivo::testing
