#include "vilivo/core/rig_check.h"

#include <cstdio>

#include "vilivo/core/bev_grid.h"

namespace vilivo {

RigCheckReport checkRig(const Rig& rig, double min_coverage) {
  RigCheckReport report;
  const VehicleParams& v = rig.vehicle;
  for (const char* name : {"front", "rear", "left", "right"})
    if (!rig.find(name))
      report.problems.push_back(std::string("no camera named '") + name +
                                "' (the surround view needs front, rear, left and right)");

  const double x_min = -v.rear_overhang, x_max = v.length - v.rear_overhang;
  const double y_max = 0.5 * v.width;
  for (const RigCamera& c : rig.cameras) {
    const Eigen::Vector3d& t = c.T_B_C.translation();
    if (t.x() < x_min - 0.5 || t.x() > x_max + 0.5 || std::abs(t.y()) > y_max + 0.5 ||
        t.z() <= 0.0 || t.z() > 3.0) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "camera '%s' at (%.3f, %.3f, %.3f) m is not mounted on the car (within 0.5 m "
                    "of the footprint, 0 < z <= 3 m)",
                    c.name.c_str(), t.x(), t.y(), t.z());
      report.problems.push_back(buf);
    }
  }

  const BevGrid grid(v.footprintCentre());
  std::vector<size_t> seen_by(rig.cameras.size(), 0);
  size_t cells = 0, one = 0, two = 0;
  for (int row = 0; row < grid.size(); ++row) {
    for (int col = 0; col < grid.size(); ++col) {
      const Eigen::Vector2d p = grid.pixelToBase({col, row});
      if (p.x() >= x_min && p.x() <= x_max && std::abs(p.y()) <= y_max) continue;
      ++cells;
      int n = 0;
      for (size_t i = 0; i < rig.cameras.size(); ++i) {
        const RigCamera& c = rig.cameras[i];
        const Eigen::Vector3d p_C = c.T_B_C.inverse() * Eigen::Vector3d(p.x(), p.y(), 0.0);
        Eigen::Vector2d px;
        if (c.model->project(p_C, &px) && c.model->inImage(px)) {
          ++n;
          ++seen_by[i];
        }
      }
      one += n >= 1;
      two += n >= 2;
    }
  }
  report.coverage_one = cells ? static_cast<double>(one) / cells : 0.0;
  report.coverage_two = cells ? static_cast<double>(two) / cells : 0.0;
  for (size_t i = 0; i < rig.cameras.size(); ++i) {
    report.coverage_per_camera.push_back(cells ? static_cast<double>(seen_by[i]) / cells : 0.0);
    if (seen_by[i] == 0)
      report.problems.push_back("camera '" + rig.cameras[i].name +
                                "' sees none of the ground around the car");
  }
  if (report.coverage_one < min_coverage) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the cameras see %.1f %% of the ground around the car; the surround view needs "
                  "at least %.1f %%",
                  100.0 * report.coverage_one, 100.0 * min_coverage);
    report.problems.push_back(buf);
  }
  return report;
}

}  // namespace vilivo
