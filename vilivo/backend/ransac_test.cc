#include "vilivo/backend/ransac.h"

#include <gtest/gtest.h>

#include "vilivo/core/counter_rng.h"

namespace vilivo {
namespace {

TEST(RansacTest, FitIsExactOnCleanPairs) {
  const SE2 T(1.0, -2.0, 0.7);
  std::vector<Eigen::Vector2d> a, b;
  for (int i = 0; i < 10; ++i) {
    b.emplace_back(i * 0.3, std::sin(i));
    a.push_back(T * b.back());
  }
  SE2 fit;
  ASSERT_TRUE(fitRigid2d(a, b, {}, &fit));
  EXPECT_NEAR(fit.x(), 1.0, 1e-12);
  EXPECT_NEAR(fit.y(), -2.0, 1e-12);
  EXPECT_NEAR(fit.theta(), 0.7, 1e-12);
}

TEST(RansacTest, FindsTheInliersAmongHalfOutliers) {
  const SE2 T(0.4, 0.1, -0.2);
  std::vector<Eigen::Vector2d> a, b;
  std::vector<bool> is_inlier;
  for (int i = 0; i < 200; ++i) {
    CounterRng r(11, RandomStream::kRansac, 0, 0, i);
    b.emplace_back(8 * r.uniform() - 4, 8 * r.uniform() - 4);
    const bool inlier = i % 2 == 0;
    a.push_back(inlier ? T * b.back() + Eigen::Vector2d(0.01 * r.normal(), 0.01 * r.normal())
                       : Eigen::Vector2d(8 * r.uniform() - 4, 8 * r.uniform() - 4));
    is_inlier.push_back(inlier);
  }
  const RansacResult res = ransacRigid2d(a, b, RansacParams{}, 3);
  ASSERT_TRUE(res.valid);
  EXPECT_NEAR(res.T_a_b.x(), 0.4, 0.01);
  EXPECT_NEAR(res.T_a_b.y(), 0.1, 0.01);
  EXPECT_NEAR(res.T_a_b.theta(), -0.2, 0.005);
  int true_in = 0;
  for (int i : res.inliers) true_in += is_inlier[i];
  EXPECT_GE(true_in, 95);                                  // nearly all 100 inliers found
  EXPECT_LE(static_cast<int>(res.inliers.size()) - true_in, 3);  // and hardly an outlier
  // Deterministic: the same frame key, the same answer.
  EXPECT_EQ(ransacRigid2d(a, b, RansacParams{}, 3).inliers, res.inliers);
}

TEST(RansacTest, TooFewPairs) {
  EXPECT_FALSE(ransacRigid2d({{0, 0}}, {{0, 0}}, RansacParams{}, 0).valid);
}

}  // namespace
}  // namespace vilivo
