#include "sim/trajectory/collision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

constexpr double kCell = 1.0;

// The footprint's corners in W, counter-clockwise.
std::array<Eigen::Vector2d, 4> footprint(const SE2& T, const VehicleParams& v, double margin) {
  const double y = 0.5 * v.width + margin;
  return rectangleCorners(T, {-v.rear_overhang - margin, -y}, {v.length - v.rear_overhang + margin, y});
}

template <size_t N, size_t M>
bool separated(const std::array<Eigen::Vector2d, N>& a, const std::array<Eigen::Vector2d, M>& b,
               const Eigen::Vector2d& axis) {
  double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
  for (const auto& p : a) {
    const double d = axis.dot(p);
    amin = std::min(amin, d);
    amax = std::max(amax, d);
  }
  for (const auto& p : b) {
    const double d = axis.dot(p);
    bmin = std::min(bmin, d);
    bmax = std::max(bmax, d);
  }
  return amax < bmin || bmax < amin;
}

// Separating-axis test of a convex quad against a (possibly degenerate) triangle.
bool overlaps(const std::array<Eigen::Vector2d, 4>& quad, const std::array<Eigen::Vector2d, 3>& tri) {
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d e = quad[(i + 1) % 4] - quad[i];
    if (separated(quad, tri, Eigen::Vector2d(-e.y(), e.x()))) return false;
  }
  bool any = false;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d e = tri[(i + 1) % 3] - tri[i];
    if (e.squaredNorm() < 1e-18) continue;
    any = true;
    if (separated(quad, tri, Eigen::Vector2d(-e.y(), e.x()))) return false;
  }
  (void)any;  // a triangle collapsed to a point is tested by the quad's axes alone
  return true;
}

}  // namespace

std::array<Eigen::Vector2d, 4> rectangleCorners(const SE2& T, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  return {T * Eigen::Vector2d(lo.x(), lo.y()), T * Eigen::Vector2d(hi.x(), lo.y()), T * Eigen::Vector2d(hi.x(), hi.y()),
          T * Eigen::Vector2d(lo.x(), hi.y())};
}

bool quadsOverlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  for (const auto* quad : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*quad)[(i + 1) % 4] - (*quad)[i];
      if (separated(a, b, Eigen::Vector2d(-e.y(), e.x()))) return false;
    }
  return true;
}

namespace {

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

ObstacleMap::ObstacleMap(const Scene& scene, double min_height, double max_height) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    if (!standsOnGround(mesh.semantic_class)) continue;
    const int id = static_cast<int>(names_.size());
    names_.push_back(mesh.name);
    for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
      Tri t;
      float zmin = 1e30f, zmax = -1e30f;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f& q = mesh.positions[mesh.indices[i + k]];
        zmin = std::min(zmin, q.z());
        zmax = std::max(zmax, q.z());
        t.p[k] = q.head<2>().cast<double>();
        lo = lo.cwiseMin(t.p[k]);
        hi = hi.cwiseMax(t.p[k]);
      }
      if (zmax <= min_height || zmin > max_height) continue;
      t.mesh = id;
      tris_.push_back(t);
    }
  }
  if (tris_.empty()) return;
  lo_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / kCell)) + 1);
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / kCell)) + 1);
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (size_t i = 0; i < tris_.size(); ++i) {
    Eigen::Vector2d a = tris_[i].p[0].cwiseMin(tris_[i].p[1]).cwiseMin(tris_[i].p[2]);
    Eigen::Vector2d b = tris_[i].p[0].cwiseMax(tris_[i].p[1]).cwiseMax(tris_[i].p[2]);
    const int x0 = static_cast<int>((a.x() - lo_.x()) / kCell), x1 = static_cast<int>((b.x() - lo_.x()) / kCell);
    const int y0 = static_cast<int>((a.y() - lo_.y()) / kCell), y1 = static_cast<int>((b.y() - lo_.y()) / kCell);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cells_[static_cast<size_t>(y) * nx_ + x].push_back(static_cast<int>(i));
  }
}

std::vector<int> ObstacleMap::candidates(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
  std::vector<int> out;
  if (cells_.empty()) return out;
  const int x0 = std::max(0, static_cast<int>(std::floor((lo.x() - lo_.x()) / kCell)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi.x() - lo_.x()) / kCell)));
  const int y0 = std::max(0, static_cast<int>(std::floor((lo.y() - lo_.y()) / kCell)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi.y() - lo_.y()) / kCell)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const auto& c = cells_[static_cast<size_t>(y) * nx_ + x];
      out.insert(out.end(), c.begin(), c.end());
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::optional<std::string> ObstacleMap::collision(const SE2& T_W_B, const VehicleParams& vehicle,
                                                  double margin) const {
  const auto quad = footprint(T_W_B, vehicle, margin);
  Eigen::Vector2d lo = quad[0], hi = quad[0];
  for (const auto& p : quad) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (int i : candidates(lo, hi)) {
    const Tri& t = tris_[i];
    if (overlaps(quad, {t.p[0], t.p[1], t.p[2]})) return names_[t.mesh];
  }
  return std::nullopt;
}

double ObstacleMap::clearance(const SE2& T_W_B, const VehicleParams& vehicle, double search) const {
  const auto quad = footprint(T_W_B, vehicle, 0.0);
  if (collision(T_W_B, vehicle)) return 0.0;
  Eigen::Vector2d lo = quad[0], hi = quad[0];
  for (const auto& p : quad) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= search;
  hi.array() += search;
  double best = search;
  for (int i : candidates(lo, hi)) {
    const Tri& t = tris_[i];
    for (int k = 0; k < 3; ++k)
      for (int e = 0; e < 4; ++e) {
        best = std::min(best, segmentDistance(t.p[k], quad[e], quad[(e + 1) % 4]));
        best = std::min(best, segmentDistance(quad[e], t.p[k], t.p[(k + 1) % 3]));
      }
  }
  return best;
}

void checkTrajectoryCollisions(const AckermannTrajectory& trajectory, const ObstacleMap& obstacles,
                               const VehicleParams& vehicle, const std::string& where) {
  for (const VehicleState& st : trajectory.samplesAlongPath(0.05)) {
    if (auto hit = obstacles.collision(st.pose, vehicle)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "at t = %.2f s (%.2f m along the path, pose x %.2f y %.2f yaw %.1f deg)",
                    st.t, st.distance, st.pose.x(), st.pose.y(), st.pose.theta() * 180.0 / M_PI);
      throw InputError(where, trajectory.manoeuvreAt(st.t),
                       "a path whose vehicle footprint stays clear of obstacles",
                       std::string(buf) + " the footprint hits '" + *hit + "'");
    }
  }
}

GroundBounds groundBounds(const Scene& scene, const std::string& scene_file) {
  GroundBounds g;
  g.lo = Eigen::Vector2d::Constant(INFINITY);
  g.hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const Mesh& m : scene.meshes)
    if (isFreeSpace(m.semantic_class))
      for (const Eigen::Vector3f& p : m.positions) {
        g.lo = g.lo.cwiseMin(p.head<2>().cast<double>());
        g.hi = g.hi.cwiseMax(p.head<2>().cast<double>());
      }
  if (!(g.lo.x() <= g.hi.x())) throw InputError(scene_file, "meshes", "drivable ground to drive on", "none");
  return g;
}

void checkTrajectoryOnGround(const AckermannTrajectory& trajectory, const GroundBounds& g, const std::string& where) {
  for (const VehicleState& s : trajectory.samplesAlongPath(0.05)) {
    const Eigen::Vector2d p = s.pose.translation();
    if (p.x() < g.lo.x() || p.x() > g.hi.x() || p.y() < g.lo.y() || p.y() > g.hi.y()) {
      char at[160];
      std::snprintf(at, sizeof at, "(%.2f, %.2f) at t = %.2f s, %.1f m along, in '%s'", p.x(), p.y(), s.t,
                    s.distance, trajectory.manoeuvreAt(s.t).c_str());
      char expected[160];
      std::snprintf(expected, sizeof expected, "a path on the scene's ground, x in [%.1f, %.1f], y in [%.1f, %.1f]",
                    g.lo.x(), g.hi.x(), g.lo.y(), g.hi.y());
      throw InputError(where, "path", expected, std::string("it leaves it at ") + at);
    }
  }
}

}  // namespace vilivo::sim
