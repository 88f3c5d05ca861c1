#include "eval/ate.h"

#include "vilivo/core/error.h"
#include "vilivo/core/se3.h"

namespace vilivo::eval {

AbsoluteErrorSamples absoluteError(const std::vector<Eigen::Isometry3d>& gt,
                                   const std::vector<Eigen::Isometry3d>& est,
                                   const Alignment& alignment) {
  VILIVO_CHECK(gt.size() == est.size());
  AbsoluteErrorSamples r;
  r.trans_m.reserve(gt.size());
  r.rot_deg.reserve(gt.size());
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const Eigen::Isometry3d a = alignment.apply(est[k]);
    r.trans_m.push_back((gt[k].translation() - a.translation()).norm());
    r.rot_deg.push_back(rotationAngle(a.linear() * gt[k].linear().transpose()) * 180.0 / M_PI);
  }
  return r;
}

}  // namespace vilivo::eval
