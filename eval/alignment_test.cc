#include "eval/alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "eval/ate.h"
#include "eval/testing.h"
#include "vilivo/core/error.h"

namespace vilivo::eval {
namespace {

std::vector<Eigen::Isometry3d> poses(const Trajectory& t) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& p : t) out.push_back(p.T_W_B);
  return out;
}

// gt = s R est + t  <=>  est = (1/s) R^T (gt - t).
Trajectory inverseSimilarity(const Trajectory& gt, double s, const Eigen::Matrix3d& R,
                             const Eigen::Vector3d& t) {
  return testing::transformed(gt, 1.0 / s, R.transpose(), -(1.0 / s) * (R.transpose() * t));
}

TEST(Alignment, ParsesNames) {
  EXPECT_EQ(parseAlignmentType("sim3"), AlignmentType::kSim3);
  EXPECT_EQ(parseAlignmentType("posyaw"), AlignmentType::kPosYaw);
  EXPECT_EQ(toString(parseAlignmentType("se3")), "se3");
  EXPECT_THROW(parseAlignmentType("SE3 "), InputError);
}

TEST(Alignment, BestYawRecoversAKnownYaw) {
  for (double theta : {-3.0, -1.0, 0.0, 0.4, 2.9}) {
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_NEAR(bestYaw(Rz.transpose()), theta, 1e-12);
  }
}

TEST(Alignment, Sim3RecoversAKnownSimilarityAndZeroesTheAte) {
  const Trajectory gt = testing::wiggle(300);
  const double s = 2.5;
  const Eigen::Matrix3d R = testing::someRotation();
  const Eigen::Vector3d t(4.0, -2.0, 1.5);
  const Trajectory est = inverseSimilarity(gt, s, R, t);
  const AlignmentResult a = alignTrajectory(poses(est), poses(gt), AlignmentType::kSim3, -1);
  EXPECT_NEAR(a.alignment.scale, s, 1e-9);
  EXPECT_LT((a.alignment.R - R).norm(), 1e-9);
  EXPECT_LT((a.alignment.t - t).norm(), 1e-8);
  EXPECT_TRUE(a.warning.empty());
  const AbsoluteErrorSamples e = absoluteError(poses(gt), poses(est), a.alignment);
  for (std::size_t k = 0; k < e.trans_m.size(); ++k) {
    EXPECT_LT(e.trans_m[k], 1e-8);
    EXPECT_LT(e.rot_deg[k], 1e-5);
  }
}

TEST(Alignment, Se3OnARigidCopyGivesZeroAteAndUnitScale) {
  const Trajectory gt = testing::wiggle(300);
  const Eigen::Matrix3d R = testing::someRotation();
  const Trajectory est = inverseSimilarity(gt, 1.0, R, Eigen::Vector3d(-3, 7, 0.5));
  const AlignmentResult a = alignTrajectory(poses(est), poses(gt), AlignmentType::kSe3, -1);
  EXPECT_EQ(a.alignment.scale, 1.0);
  EXPECT_LT((a.alignment.R - R).norm(), 1e-9);
  const AbsoluteErrorSamples e = absoluteError(poses(gt), poses(est), a.alignment);
  for (double v : e.trans_m) EXPECT_LT(v, 1e-8);
}

// A straight drive: the positions lie along one line, so se3 and sim3 cannot tell a rotation about
// it (noise would pick one, up to a half turn); they fall back to a yaw-only rotation and say so.
TEST(Alignment, CollinearPositionsFallBackToAYawOnlyRotation) {
  Trajectory gt, est;
  for (int k = 0; k < 200; ++k) {
    StampedPose p;
    p.timestamp = 0.1 * k;
    p.T_W_B = Eigen::Isometry3d::Identity();
    p.T_W_B.translation() = Eigen::Vector3d(0.05 * k, 0.0, 0.0);
    gt.push_back(p);
    // The estimate: the same line, yawed and shifted, with millimetre noise across it.
    StampedPose q = p;
    const double noise_y = 0.001 * std::sin(1.7 * k), noise_z = 0.001 * std::cos(2.3 * k);
    q.T_W_B.translation() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                            Eigen::Vector3d(0.05 * k, noise_y, noise_z) + Eigen::Vector3d(1, 2, 0);
    est.push_back(q);
  }
  for (const AlignmentType type : {AlignmentType::kSe3, AlignmentType::kSim3}) {
    const AlignmentResult a = alignTrajectory(poses(est), poses(gt), type, -1);
    EXPECT_TRUE(a.yaw_only_fallback) << toString(type);
    EXPECT_NE(a.warning.find("lie along one line"), std::string::npos) << a.warning;
    // A rotation about the vertical only, undoing the 0.3 rad yaw.
    EXPECT_NEAR(a.alignment.R(2, 2), 1.0, 1e-12) << toString(type);
    EXPECT_NEAR(std::atan2(a.alignment.R(1, 0), a.alignment.R(0, 0)), -0.3, 1e-3) << toString(type);
  }
  // A drive that turns is not collinear: no fallback.
  const Trajectory curve = testing::wiggle(300);
  EXPECT_FALSE(alignTrajectory(poses(curve), poses(curve), AlignmentType::kSe3, -1).yaw_only_fallback);
}

TEST(Alignment, Se3DoesNotAbsorbAScaleError) {
  const Trajectory gt = testing::wiggle(300);
  const Trajectory est = testing::transformed(gt, 1.1, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  const AlignmentResult se3 = alignTrajectory(poses(est), poses(gt), AlignmentType::kSe3, -1);
  const AlignmentResult sim3 = alignTrajectory(poses(est), poses(gt), AlignmentType::kSim3, -1);
  EXPECT_EQ(se3.alignment.scale, 1.0);
  EXPECT_NEAR(sim3.alignment.scale, 1.0 / 1.1, 1e-12);
  double max_se3 = 0;
  for (double v : absoluteError(poses(gt), poses(est), se3.alignment).trans_m) max_se3 = std::max(max_se3, v);
  EXPECT_GT(max_se3, 0.5);
}

TEST(Alignment, OwnUmeyamaAgreesWithEigensOnNoisyData) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<Eigen::Vector3d> model, data;
  Eigen::Matrix3Xd M(3, 50), D(3, 50);
  const Eigen::Matrix3d R = testing::someRotation();
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d d(std::cos(i * 0.3) * 5, i * 0.2, std::sin(i * 0.17));
    const Eigen::Vector3d m = 1.7 * (R * d) + Eigen::Vector3d(1, 2, 3) +
                              Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    model.push_back(m);
    data.push_back(d);
    M.col(i) = m;
    D.col(i) = d;
  }
  for (bool with_scale : {true, false}) {
    const Eigen::Matrix4d T = Eigen::umeyama(D, M, with_scale);
    const Alignment a = umeyama(model, data, !with_scale, false);
    const double s = with_scale ? T.block<3, 1>(0, 0).norm() : 1.0;
    EXPECT_NEAR(a.scale, s, 1e-9);
    EXPECT_LT((a.scale * a.R - T.block<3, 3>(0, 0)).norm(), 1e-9);
    EXPECT_LT((a.t - T.block<3, 1>(0, 3)).norm(), 1e-9);
  }
}

TEST(Alignment, PosYawRecoversYawAndTranslationAndStaysAboutZ) {
  const Trajectory gt = testing::wiggle(300);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d t(5, -1, 0.25);
  const Trajectory est = inverseSimilarity(gt, 1.0, Rz, t);
  const AlignmentResult a = alignTrajectory(poses(est), poses(gt), AlignmentType::kPosYaw, -1);
  EXPECT_LT((a.alignment.R - Rz).norm(), 1e-9);
  EXPECT_LT((a.alignment.t - t).norm(), 1e-8);
  // With a roll and pitch in the transform, posyaw may not use them: the rotation keeps z.
  const Trajectory tilted = inverseSimilarity(gt, 1.0, testing::someRotation(), t);
  const AlignmentResult b = alignTrajectory(poses(tilted), poses(gt), AlignmentType::kPosYaw, -1);
  EXPECT_NEAR(b.alignment.R(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(b.alignment.R(0, 2), 0.0, 1e-12);
  EXPECT_NEAR(b.alignment.R(2, 0), 0.0, 1e-12);
  EXPECT_EQ(b.alignment.scale, 1.0);
}

TEST(Alignment, FirstNFramesOnlyFitsThoseFrames) {
  const Trajectory gt = testing::wiggle(300);
  const Eigen::Matrix3d R = testing::someRotation();
  Trajectory est = inverseSimilarity(gt, 1.0, R, Eigen::Vector3d(1, 1, 1));
  // The estimate drifts away after pose 50.
  for (std::size_t k = 50; k < est.size(); ++k) est[k].T_W_B.translation().z() += 0.01 * double(k - 50);
  const AlignmentResult a = alignTrajectory(poses(est), poses(gt), AlignmentType::kSe3, 50);
  EXPECT_EQ(a.frames_used, 50);
  EXPECT_LT((a.alignment.R - R).norm(), 1e-9);
  const AlignmentResult all = alignTrajectory(poses(est), poses(gt), AlignmentType::kSe3, -1);
  EXPECT_GT((all.alignment.R - R).norm(), 1e-3);
}

TEST(Alignment, SingleFrameSe3AndPosYawUseTheFirstPose) {
  const Trajectory gt = testing::wiggle(100);
  Trajectory est = inverseSimilarity(gt, 1.0, testing::someRotation(), Eigen::Vector3d(2, 0, 1));
  for (std::size_t k = 1; k < est.size(); ++k) est[k].T_W_B.translation().x() += 0.1 * k;  // drift
  const AlignmentResult a = alignTrajectory(poses(est), poses(gt), AlignmentType::kSe3, 1);
  const Eigen::Isometry3d first = a.alignment.apply(est[0].T_W_B);
  EXPECT_LT((first.matrix() - gt[0].T_W_B.matrix()).norm(), 1e-9);
  // posyaw on one pose: the position of the first pose is matched exactly, R is about z.
  const AlignmentResult b = alignTrajectory(poses(est), poses(gt), AlignmentType::kPosYaw, 1);
  EXPECT_LT((b.alignment.apply(Eigen::Vector3d(est[0].T_W_B.translation())) - gt[0].T_W_B.translation()).norm(), 1e-9);
  EXPECT_NEAR(b.alignment.R(2, 2), 1.0, 1e-12);
}

TEST(Alignment, NoneIsTheIdentity) {
  const Trajectory gt = testing::wiggle(10);
  const AlignmentResult a = alignTrajectory(poses(gt), poses(gt), AlignmentType::kNone, -1);
  EXPECT_EQ(a.alignment.scale, 1.0);
  EXPECT_TRUE(a.alignment.R.isIdentity());
  EXPECT_TRUE(a.alignment.t.isZero());
}

TEST(Alignment, RejectsWhatCannotDetermineIt) {
  const Trajectory gt = testing::wiggle(10);
  EXPECT_THROW(alignTrajectory(poses(gt), poses(gt), AlignmentType::kSim3, 1), InputError);
  EXPECT_THROW(alignTrajectory({}, {}, AlignmentType::kSe3, -1), InputError);
  EXPECT_THROW(alignTrajectory(poses(gt), poses(gt), AlignmentType::kSe3, 0), InputError);
  Trajectory still = gt;
  for (auto& p : still) p.T_W_B.translation() = Eigen::Vector3d(1, 2, 3);
  EXPECT_THROW(alignTrajectory(poses(still), poses(gt), AlignmentType::kSim3, -1), InputError);
  const AlignmentResult se3 = alignTrajectory(poses(still), poses(gt), AlignmentType::kSe3, -1);
  EXPECT_FALSE(se3.warning.empty());
}

TEST(Alignment, TooManyFramesIsClampedWithAWarning) {
  const Trajectory gt = testing::wiggle(10);
  const AlignmentResult a = alignTrajectory(poses(gt), poses(gt), AlignmentType::kSe3, 50);
  EXPECT_EQ(a.frames_used, 10);
  EXPECT_NE(a.warning.find("exceeds"), std::string::npos);
}

}  // namespace
}  // namespace vilivo::eval
