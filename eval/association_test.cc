#include "eval/association.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

namespace vilivo::eval {
namespace {

Trajectory stamps(const std::vector<double>& t) {
  Trajectory out;
  for (double s : t) {
    StampedPose p;
    p.timestamp = s;
    out.push_back(p);
  }
  return out;
}

// rpg's associate(): all pairs, sorted by (diff, i, j), taken greedily, sorted by estimate index.
std::vector<Match> referenceAssociate(const std::vector<double>& a, const std::vector<double>& b,
                                      double max_diff) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> c;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (std::abs(a[i] - b[j]) < max_diff) c.emplace_back(std::abs(a[i] - b[j]), i, j);
  std::sort(c.begin(), c.end());
  std::vector<bool> ua(a.size()), ub(b.size());
  std::vector<Match> m;
  for (const auto& [d, i, j] : c)
    if (!ua[i] && !ub[j]) {
      ua[i] = ub[j] = true;
      m.push_back({i, j});
    }
  std::sort(m.begin(), m.end(), [](const Match& x, const Match& y) { return x.est < y.est; });
  return m;
}

TEST(Association, IdenticalStampsMatchOneToOne) {
  const auto m = associate(stamps({1, 2, 3}), stamps({1, 2, 3}));
  ASSERT_EQ(m.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(m[k].est, k);
    EXPECT_EQ(m[k].gt, k);
  }
}

TEST(Association, WindowIsStrictlyBelowMaxDifference) {
  EXPECT_EQ(associate(stamps({0.01}), stamps({0.0})).size(), 1u);
  EXPECT_EQ(associate(stamps({0.03}), stamps({0.0})).size(), 0u);
  // 0.02 - 0.0 is exactly the window: rpg uses abs(a - b) < max_difference.
  EXPECT_EQ(associate(stamps({0.02}), stamps({0.0})).size(), 0u);
}

TEST(Association, ClosestPairsFirstNotNearestNeighbour) {
  // Nearest-neighbour would give both estimates gt 1; closest-first takes (e1, g1) at 0.001 first,
  // then (e0, g1) is blocked and (e0, g0) at 0.008 is taken.
  const auto m = associate(stamps({0.008, 0.016}), stamps({0.0, 0.015}));
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].est, 0u);
  EXPECT_EQ(m[0].gt, 0u);
  EXPECT_EQ(m[1].est, 1u);
  EXPECT_EQ(m[1].gt, 1u);
}

TEST(Association, EachGroundTruthPoseUsedOnce) {
  const auto m = associate(stamps({0.990, 1.005}), stamps({1.0}));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].est, 1u);  // the closer one
}

TEST(Association, OffsetIsAddedToTheGroundTruth) {
  EXPECT_EQ(associate(stamps({10.0, 11.0}), stamps({0.0, 1.0})).size(), 0u);
  const auto m = associate(stamps({10.0, 11.0}), stamps({0.0, 1.0}), 0.02, 10.0);
  EXPECT_EQ(m.size(), 2u);
}

TEST(Association, MatchesTheQuadraticReferenceOnJitteredStamps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.015, 0.015);
  std::vector<double> a, b;
  for (int i = 0; i < 400; ++i) a.push_back(i * 0.033 + jitter(rng));  // 30 Hz estimate
  for (int i = 0; i < 500; ++i) b.push_back(i * 0.025 + jitter(rng));  // 40 Hz ground truth
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  const auto got = associate(stamps(a), stamps(b));
  const auto want = referenceAssociate(a, b, 0.02);
  ASSERT_EQ(got.size(), want.size());
  ASSERT_GT(got.size(), 100u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].est, want[k].est);
    EXPECT_EQ(got[k].gt, want[k].gt);
  }
}

}  // namespace
}  // namespace vilivo::eval
