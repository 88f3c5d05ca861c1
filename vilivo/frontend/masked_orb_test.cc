#include "vilivo/frontend/masked_orb.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstring>

#include "vilivo/core/simd.h"
#include "vilivo/frontend/ground_features.h"

namespace vilivo {
namespace {

// Ground-like grain with some structure (blobs, lines) so every level has corners.
cv::Mat texture(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat g(size, CV_8UC1);
  rng.fill(g, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(g, g, cv::Size(5, 5), 1.3);
  for (int i = 0; i < 40; ++i) {
    const cv::Point c(rng.uniform(0, size.width), rng.uniform(0, size.height));
    cv::circle(g, c, rng.uniform(2, 12), cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
    cv::line(g, c, c + cv::Point(rng.uniform(-40, 40), rng.uniform(-40, 40)),
             cv::Scalar(rng.uniform(0, 256)), rng.uniform(1, 3));
  }
  return g;
}

// Free space with holes: a car-shaped block, a wall band, random obstacles.
cv::Mat freeSpace(cv::Size size, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat m(size, CV_8UC1, cv::Scalar(255));
  m(cv::Rect(size.width * 2 / 5, size.height / 3, size.width / 5, size.height / 3)).setTo(0);
  m(cv::Rect(0, 0, size.width, size.height / 8)).setTo(0);
  for (int i = 0; i < 12; ++i)
    cv::circle(m, cv::Point(rng.uniform(0, size.width), rng.uniform(0, size.height)),
               rng.uniform(3, 30), cv::Scalar(0), cv::FILLED);
  return m;
}

void expectLikeCvOrb(const OrbParams& p, const cv::Mat& grey, const cv::Mat& mask,
                     const std::string& what) {
  SCOPED_TRACE(what);
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(p.max_features, p.scale_factor, p.levels,
                                               p.edge_threshold, 0, 2, cv::ORB::HARRIS_SCORE,
                                               p.patch_size, p.fast_threshold);
  std::vector<cv::KeyPoint> want, got;
  cv::Mat want_d, got_d;
  orb->detectAndCompute(grey, mask, want, want_d);
  MaskedOrb(p, grey.size()).detectAndCompute(grey, mask, got, got_d);
  ASSERT_EQ(want.size(), got.size());
  // Debian builds OpenCV for arm64 with GCC's default contraction into FMA, so there cv::ORB's
  // Harris responses and orientations differ from x86's in the last bits; MaskedOrb keeps x86's
  // (the project is compiled without contraction; scripts/test-aarch64.sh checks its bytes
  // against x86's). Elsewhere than x86, the same keypoints and nearly the same values.
#if defined(__x86_64__) || defined(__i386__)
  constexpr bool kOpenCvRoundsAsX86 = true;
#else
  constexpr bool kOpenCvRoundsAsX86 = false;
#endif
  for (size_t i = 0; i < want.size(); ++i) {
    const cv::KeyPoint &w = want[i], &g = got[i];
    const bool values = kOpenCvRoundsAsX86
                            ? w.angle == g.angle && w.response == g.response
                            : std::abs(w.angle - g.angle) < 1e-2f &&
                                  std::abs(w.response - g.response) <= 1e-5f * std::abs(w.response);
    ASSERT_TRUE(w.pt == g.pt && w.size == g.size && values && w.octave == g.octave && w.class_id == g.class_id)
        << "keypoint " << i << ": (" << w.pt.x << "," << w.pt.y << ") octave " << w.octave << " angle " << w.angle
        << " response " << w.response << " vs (" << g.pt.x << "," << g.pt.y << ") octave " << g.octave << " angle "
        << g.angle << " response " << g.response;
  }
  ASSERT_EQ(want_d.rows, got_d.rows);
  if (!want.empty()) {
    ASSERT_EQ(got_d.type(), CV_8UC1);
    ASSERT_EQ(got_d.cols, 32);
    // An orientation a hair apart can move a rotated pattern point by one pixel: a few bits.
    EXPECT_LE(cv::norm(want_d, got_d, cv::NORM_HAMMING), kOpenCvRoundsAsX86 ? 0.0 : 0.01 * 256 * want_d.rows);
  }
}

OrbParams groundParams() { return GroundFeatureParams{}.orb(); }

TEST(MaskedOrbTest, SameFeaturesAsCvOrbOnTheSurroundView) {
  const cv::Size size(384, 384);
  forEachSimdTarget([&](const SimdTarget& t) {
    for (uint64_t seed = 1; seed <= 3; ++seed)
      expectLikeCvOrb(groundParams(), texture(size, seed), freeSpace(size, seed),
                      "free space " + std::to_string(seed) + " on " + t.name);
  });
  for (uint64_t seed = 4; seed <= 6; ++seed) {
    const cv::Mat grey = texture(size, seed);
    expectLikeCvOrb(groundParams(), grey, freeSpace(size, seed), "free space " + std::to_string(seed));
    expectLikeCvOrb(groundParams(), grey, cv::Mat(), "no mask " + std::to_string(seed));
  }
  const cv::Mat grey = texture(size, 9);
  cv::Mat corner(size, CV_8UC1, cv::Scalar(0));
  corner(cv::Rect(250, 260, 120, 110)).setTo(255);  // FAST over a small window only
  expectLikeCvOrb(groundParams(), grey, corner, "corner mask");
  expectLikeCvOrb(groundParams(), grey, cv::Mat(size, CV_8UC1, cv::Scalar(0)), "empty mask");
  cv::Mat grey_mask = freeSpace(size, 4) / 2 + 1;  // non-binary mask: non-zero is detection
  expectLikeCvOrb(groundParams(), grey, grey_mask, "grey mask");
}

// Other parameters: more levels than a small image holds (upper levels lose every corner to the
// edge threshold), few features, a patch larger than the edge threshold (samples read the
// reflected borders), a flat image.
TEST(MaskedOrbTest, SameFeaturesAsCvOrbForOtherParameters) {
  OrbParams p = groundParams();
  p.levels = 8;
  expectLikeCvOrb(p, texture(cv::Size(160, 120), 2), freeSpace(cv::Size(160, 120), 2), "8 levels, 160x120");
  p = groundParams();
  p.max_features = 37;
  p.scale_factor = 1.5f;
  expectLikeCvOrb(p, texture(cv::Size(301, 257), 3), freeSpace(cv::Size(301, 257), 3), "37 features");
  p = groundParams();
  p.edge_threshold = 5;
  p.patch_size = 15;
  p.fast_threshold = 5;
  expectLikeCvOrb(p, texture(cv::Size(200, 180), 4), cv::Mat(), "edge 5, patch 15");
  expectLikeCvOrb(groundParams(), cv::Mat(100, 120, CV_8UC1, cv::Scalar(90)), cv::Mat(), "flat");
  expectLikeCvOrb(groundParams(), texture(cv::Size(30, 30), 5), cv::Mat(), "smaller than the edges");
  p = groundParams();
  p.patch_size = 31;  // cv::ORB's learned pattern: handed to cv::ORB
  p.edge_threshold = 31;
  expectLikeCvOrb(p, texture(cv::Size(384, 384), 6), freeSpace(cv::Size(384, 384), 6), "patch 31");
}

// An image of another size than the one prepared for gives its own features, still cv::ORB's.
TEST(MaskedOrbTest, OtherImageSizesArePreparedPerCall) {
  const MaskedOrb orb(groundParams(), cv::Size(384, 384));
  const cv::Mat grey = texture(cv::Size(256, 200), 8), mask = freeSpace(cv::Size(256, 200), 8);
  std::vector<cv::KeyPoint> got, want;
  cv::Mat got_d, want_d;
  orb.detectAndCompute(grey, mask, got, got_d);
  MaskedOrb(groundParams(), grey.size()).detectAndCompute(grey, mask, want, want_d);
  ASSERT_EQ(got.size(), want.size());
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(cv::norm(got_d, want_d, cv::NORM_HAMMING), 0);
}

TEST(MaskedOrbTest, RejectsBadInput) {
  EXPECT_THROW(MaskedOrb(OrbParams{500, 1.0f, 4, 19, 19, 12}, cv::Size(384, 384)), std::exception);
  EXPECT_THROW(MaskedOrb(OrbParams{500, 1.2f, 0, 19, 19, 12}, cv::Size(384, 384)), std::exception);
  const MaskedOrb orb(groundParams(), cv::Size(64, 64));
  std::vector<cv::KeyPoint> k;
  cv::Mat d;
  EXPECT_THROW(orb.detectAndCompute(cv::Mat(64, 64, CV_8UC3), cv::Mat(), k, d), std::exception);
  EXPECT_THROW(orb.detectAndCompute(cv::Mat(64, 64, CV_8UC1), cv::Mat(32, 64, CV_8UC1), k, d),
               std::exception);
}

}  // namespace
}  // namespace vilivo
