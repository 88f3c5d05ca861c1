#include "eval/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "eval/testing.h"
#include "vilivo/core/error.h"

namespace vilivo::eval {
namespace {

void expectAllZero(const EvalResult& r, double tol) {
  EXPECT_LT(r.ate_trans.max, tol);
  EXPECT_LT(r.ate_rot.max, 1e-4);
  for (const auto& l : r.relative_errors) {
    EXPECT_GT(l.trans_m.num_samples, 0u) << l.label;
    EXPECT_LT(l.trans_m.max, tol) << l.label;
    EXPECT_LT(l.rot_deg.max, 1e-4) << l.label;
  }
}

TEST(Evaluation, SameTrajectoryHasZeroErrorAtTheDefaultLengths) {
  const Trajectory gt = testing::wiggle(400);
  const EvalResult r = evaluate(gt, gt, EvalOptions{});
  EXPECT_EQ(r.matches.size(), 400u);
  ASSERT_EQ(r.relative_errors.size(), 5u);
  EXPECT_EQ(r.relative_errors[0].label, "10%");
  EXPECT_EQ(r.relative_errors[4].label, "50%");
  EXPECT_DOUBLE_EQ(r.relative_errors[2].samples.length, truncateDecimals(0.3 * r.gt_length, 2));
  expectAllZero(r, 1e-9);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(Evaluation, Sim3CopyAlignsToZeroUnderSim3ButNotSe3) {
  const Trajectory gt = testing::wiggle(400);
  const Trajectory est = testing::transformed(gt, 0.4, testing::someRotation(), Eigen::Vector3d(3, 2, 1));
  EvalOptions o;
  o.alignment = AlignmentType::kSim3;
  const EvalResult r = evaluate(gt, est, o);
  EXPECT_NEAR(r.alignment.alignment.scale, 2.5, 1e-9);
  expectAllZero(r, 1e-8);
  o.alignment = AlignmentType::kSe3;
  const EvalResult s = evaluate(gt, est, o);
  EXPECT_GT(s.ate_trans.rmse, 0.5);
  // Without the scale, the estimate's segments are 40 % of the true length: a 60 % RE.
  EXPECT_NEAR(s.relative_errors[0].trans_perc.median, 60.0, 10.0);
}

TEST(Evaluation, RigidCopyUnderSe3HasZeroAte) {
  const Trajectory gt = testing::wiggle(400);
  const Trajectory est = testing::transformed(gt, 1.0, testing::someRotation(), Eigen::Vector3d(-5, 1, 0));
  expectAllZero(evaluate(gt, est, EvalOptions{}), 1e-8);
  EvalOptions none;
  none.alignment = AlignmentType::kNone;
  const EvalResult n = evaluate(gt, est, none);
  EXPECT_GT(n.ate_trans.mean, 1.0);                       // not aligned: large ATE
  EXPECT_LT(n.relative_errors[1].trans_m.max, 1e-8);      // RE does not depend on alignment
}

TEST(Evaluation, ExplicitLengthsAndTooLongLengthWarns) {
  const Trajectory gt = testing::wiggle(400);
  EvalOptions o;
  o.lengths = {5.0, 2.5, 500.0};
  const EvalResult r = evaluate(gt, gt, o);
  ASSERT_EQ(r.relative_errors.size(), 3u);
  EXPECT_EQ(r.relative_errors[0].label, "5m");
  EXPECT_EQ(r.relative_errors[1].label, "2.5m");
  EXPECT_GT(r.relative_errors[1].trans_m.num_samples, 10u);
  EXPECT_EQ(r.relative_errors[2].trans_m.num_samples, 0u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("500m"), std::string::npos);
  EXPECT_NE(r.warnings[0].find("fewer than two segments"), std::string::npos);
}

TEST(Evaluation, PartialOverlapIsStatedAsAWarning) {
  const Trajectory gt = testing::wiggle(100);
  Trajectory est = testing::wiggle(400);
  const EvalResult r = evaluate(gt, est, EvalOptions{});
  EXPECT_EQ(r.matches.size(), 100u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("only 100 of 400"), std::string::npos);
}

TEST(Evaluation, NoAssociationIsAClearError) {
  const Trajectory gt = testing::wiggle(100, 0.1, 0.0);
  const Trajectory est = testing::wiggle(100, 0.1, 1000.0);
  try {
    evaluate(gt, est, EvalOptions{});
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no association"), std::string::npos) << e.what();
  }
}

TEST(Evaluation, FewerThanTwoMatchesIsAnError) {
  const Trajectory gt = testing::wiggle(100, 0.1, 0.0);
  Trajectory est = testing::wiggle(100, 0.1, 9.9);  // only the first stamp (9.9) meets gt's last
  EXPECT_THROW(evaluate(gt, est, EvalOptions{}), InputError);
}

TEST(Evaluation, NonFiniteAndNonRotationPosesAreRejected) {
  const Trajectory gt = testing::wiggle(50);
  Trajectory nan = gt;
  nan[7].T_W_B.translation().y() = std::nan("");
  EXPECT_THROW(evaluate(gt, nan, EvalOptions{}), InputError);
  Trajectory skew = gt;
  skew[3].T_W_B.linear() *= 1.2;
  EXPECT_THROW(evaluate(skew, gt, EvalOptions{}), InputError);
  EXPECT_THROW(evaluate(Trajectory{}, gt, EvalOptions{}), InputError);
}

TEST(Evaluation, BadOptionsAreRejected) {
  const Trajectory gt = testing::wiggle(50);
  EvalOptions o;
  o.percents = {0.0};
  EXPECT_THROW(evaluate(gt, gt, o), InputError);
  o.percents = {150.0};
  EXPECT_THROW(evaluate(gt, gt, o), InputError);
  EvalOptions l;
  l.lengths = {-1.0};
  EXPECT_THROW(evaluate(gt, gt, l), InputError);
}

TEST(Evaluation, StandingStillGroundTruthWarnsInsteadOfDividingByZero) {
  Trajectory gt = testing::wiggle(50);
  for (auto& p : gt) p.T_W_B.translation().setZero();
  const EvalResult r = evaluate(gt, gt, EvalOptions{});
  EXPECT_TRUE(r.relative_errors.empty());
  ASSERT_FALSE(r.warnings.empty());
}

// The TUM parser is the boundary eval reads through: a non-TUM file, a NaN and a non-unit
// quaternion are InputErrors that name the file and line.
TEST(Evaluation, BadTumInputIsAnInputErrorWithFileAndLine) {
  const char* bad[] = {
      "<html>not a trajectory</html>\n",
      "0 1 2 3 0 0 0 1\n1 nan 2 3 0 0 0 1\n",
      "0 1 2 3 0 0 0 1\n1 1 2 3 0 0 0 1.5\n",
      "0 1 2 3 0 0 0\n",
  };
  for (const char* text : bad) {
    std::istringstream in(text);
    try {
      parseTum(in, "est.tum");
      FAIL() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("est.tum:"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace vilivo::eval
