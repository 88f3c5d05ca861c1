#include "eval/association.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "vilivo/core/error.h"

namespace vilivo::eval {

std::vector<Match> associate(const Trajectory& est, const Trajectory& gt, double max_difference,
                             double offset) {
  VILIVO_CHECK(max_difference >= 0.0);
  struct Candidate {
    double diff;
    std::size_t est, gt;
  };
  std::vector<Candidate> candidates;
  std::size_t lo = 0;  // first gt index whose stamp may still be within range
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double a = est[i].timestamp;
    while (lo < gt.size() && gt[lo].timestamp + offset <= a - max_difference) ++lo;
    for (std::size_t j = lo; j < gt.size(); ++j) {
      const double b = gt[j].timestamp + offset;
      if (b >= a + max_difference) break;
      const double diff = std::abs(a - b);
      if (diff < max_difference) candidates.push_back({diff, i, j});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.diff, x.est, x.gt) < std::tie(y.diff, y.est, y.gt);
  });
  std::vector<char> est_used(est.size(), 0), gt_used(gt.size(), 0);
  std::vector<Match> matches;
  for (const Candidate& c : candidates) {
    if (est_used[c.est] || gt_used[c.gt]) continue;
    est_used[c.est] = gt_used[c.gt] = 1;
    matches.push_back({c.est, c.gt});
  }
  std::sort(matches.begin(), matches.end(),
            [](const Match& x, const Match& y) { return std::tie(x.est, x.gt) < std::tie(y.est, y.gt); });
  return matches;
}

}  // namespace vilivo::eval
