#include "vilivo/frontend/surround_view.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vilivo/core/error.h"

namespace vilivo {

namespace {

static_assert(kMaskFree == 255 && kMaskObstacle == 0);

double smoothstep01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

void requireSurroundCameras(const Rig& rig, const std::string& where) {
  for (const char* name : kSurroundCameras)
    if (!rig.find(name))
      throw InputError(where, "cameras",
                       "the four cameras front, rear, left and right of a surround view",
                       std::string("no camera '") + name + "'");
}

void requireGroundHomographies(const Rig& rig, const std::string& where) {
  for (const RigCamera& c : rig.cameras)
    if (!c.ground_homography)
      throw InputError(where, "cameras[" + c.name + "].ground_homography",
                       "a ground homography per camera (a rig made from a ground-homography calibration) for "
                       "the surround view from homographies",
                       "none");
}

SurroundView::SurroundView(const Rig& rig, const SurroundViewOptions& options)
    : grid_(rig.vehicle.footprintCentre(), options.size, options.extent_m),
      options_(options),
      vehicle_(rig.vehicle) {
  for (const char* name : kSurroundCameras)
    VILIVO_CHECK_MSG(rig.find(name), "the surround view needs a camera named " << name);
  static_assert(kCameraShift + kCameraBits == 32 && kSlots == kMaxCamerasPerPixel);
  VILIVO_CHECK(rig.cameras.size() <= (1u << kCameraBits));
  VILIVO_CHECK(options.seam_band_m >= 0.0 && options.feather_px > 0.0);
  for (const RigCamera& c : rig.cameras) {
    cameras_.push_back({c.name, c.model->width(), c.model->height()});
    VILIVO_CHECK_MSG(static_cast<uint64_t>(c.model->width()) * c.model->height() < (1ULL << kOffsetBits),
                     "camera " << c.name << ": the surround view takes images of fewer than 2^24 pixels");
    VILIVO_CHECK_MSG(options.ground_mapping != GroundMapping::kHomography || c.ground_homography,
                     "camera " << c.name << ": the surround view from homographies needs one per camera");
  }

  const int N = grid_.size();
  const size_t n_px = static_cast<size_t>(N) * N;
  tap_count_.assign(n_px, 0);
  first_tap_.assign(n_px + 1, 0);
  // Empty slots: zero weights and rank on camera 0's first pixel (a valid address to read).
  slot_code_.assign(n_px * kSlots, 0);
  slot_weight_.assign(slot_code_.size() * 4, 0);
  observed_ = cv::Mat(N, N, CV_8UC1, cv::Scalar(kMaskFree));

  // Per camera, the map from a ground point (x, y, 1) in B to a point on its ray in C: T_C_B's
  // first two columns and translation, or K_u^-1 H^-1 (the sign that puts the ground in front).
  std::vector<Eigen::Matrix3d> M_C_g;
  for (const RigCamera& c : rig.cameras) {
    const Eigen::Isometry3d T_C_B = c.T_B_C.inverse();
    Eigen::Matrix3d M;
    M << T_C_B.linear().col(0), T_C_B.linear().col(1), T_C_B.translation();
    if (options.ground_mapping == GroundMapping::kHomography) {
      const Eigen::Matrix3d H = c.ground_homography->K_u.inverse() *
                                c.ground_homography->H_ground_from_undistorted.inverse();
      // A ground point in front of the camera by its extrinsics: below it, or 2 m ahead of it.
      Eigen::Vector2d ahead = c.T_B_C.linear().col(2).head<2>();
      if (ahead.norm() > 1e-6) ahead = 2.0 * ahead.normalized();
      const Eigen::Vector3d g(c.T_B_C.translation().x() + ahead.x(), c.T_B_C.translation().y() + ahead.y(), 1.0);
      M = (H * g).z() >= 0.0 ? H : Eigen::Matrix3d(-H);
    }
    M_C_g.push_back(M);
  }

  // Every camera that sees each pixel's ground point: the fisheye pixel, its weight (ground
  // resolution squared times the feather squared) and its feather.
  struct Candidate {
    int camera;
    Eigen::Vector2d px;
    double weight;
    double feather;
  };
  std::vector<Candidate> all;
  std::vector<uint32_t> first_candidate(n_px + 1, 0);
  cv::Mat best(N, N, CV_8UC1, cv::Scalar(0xFF));  // the camera of the largest weight
  for (int v = 0; v < N; ++v) {
    for (int u = 0; u < N; ++u) {
      const size_t p = static_cast<size_t>(v) * N + u;
      first_candidate[p] = static_cast<uint32_t>(all.size());
      if (inFootprint(u, v)) continue;
      const Eigen::Vector2d g = grid_.pixelToBase(Eigen::Vector2d(u, v));
      const size_t begin = all.size();
      for (size_t ci = 0; ci < rig.cameras.size(); ++ci) {
        const CameraModel& m = *rig.cameras[ci].model;
        const Eigen::Vector3d p_C = M_C_g[ci] * Eigen::Vector3d(g.x(), g.y(), 1.0);
        Eigen::Vector2d px;
        CameraModel::Jacobian23 J;
        if (!m.project(p_C, &px, &J)) continue;
        // Bilinear interpolation needs the pixel and its right and lower neighbours.
        if (!(px.x() >= 0.0 && px.y() >= 0.0 && px.x() <= m.width() - 1.0 &&
              px.y() <= m.height() - 1.0))
          continue;
        // The vehicle's own body, not the ground.
        if (!rig.cameras[ci].body_mask_px.empty() && rig.cameras[ci].inBodyMask(px)) continue;
        // Ground resolution: |det| of d px / d (x, y) on the ground, pixels^2 per m^2.
        const double res2 = std::abs((J * M_C_g[ci].leftCols<2>()).determinant());
        // Distance to the image border and to the lens's edge (along the same azimuth).
        const double d_img = std::min({px.x(), px.y(), m.width() - 1.0 - px.x(),
                                       m.height() - 1.0 - px.y()});
        double d_lens = d_img;
        const double th_max = m.maxTheta() - 1e-9;
        const Eigen::Vector3d b = p_C.normalized();
        const double phi = std::atan2(b.y(), b.x());
        Eigen::Vector2d px_edge;
        if (m.project(Eigen::Vector3d(std::sin(th_max) * std::cos(phi),
                                      std::sin(th_max) * std::sin(phi), std::cos(th_max)),
                      &px_edge))
          d_lens = (px_edge - px).norm();
        const double f = smoothstep01(d_img / options_.feather_px) *
                         smoothstep01(d_lens / options_.feather_px);
        const double w = res2 * f * f;
        if (w > 0.0 && std::isfinite(w)) all.push_back({static_cast<int>(ci), px, w, f});
      }
      std::sort(all.begin() + static_cast<long>(begin), all.end(),
                [](const Candidate& a, const Candidate& b) { return a.weight > b.weight; });
      if (all.size() > begin) best.at<uint8_t>(v, u) = static_cast<uint8_t>(all[begin].camera);
    }
  }
  first_candidate.back() = static_cast<uint32_t>(all.size());

  // With a seam band: per camera the signed distance (m) of each pixel to the edge of its region
  // (where it has the largest weight), positive inside; pixel centres half a pixel either side of
  // the edge.
  std::vector<cv::Mat> signed_m;
  if (options.seam == SeamBlend::kBand)
    for (size_t ci = 0; ci < rig.cameras.size(); ++ci) {
      const cv::Mat region = best == static_cast<int>(ci);
      cv::Mat inside, outside;
      cv::distanceTransform(region, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      cv::distanceTransform(~region, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      cv::Mat d = cv::Mat(region.size(), CV_32F);
      for (int v = 0; v < N; ++v)
        for (int u = 0; u < N; ++u)
          d.at<float>(v, u) = static_cast<float>(
              (region.at<uint8_t>(v, u) ? inside.at<float>(v, u) - 0.5 : 0.5 - outside.at<float>(v, u)) *
              grid_.metresPerPixel());
      signed_m.push_back(d);
    }

  struct BlendTap {
    int camera;
    Eigen::Vector2d px;
    double weight;
  };
  std::vector<BlendTap> blend;
  for (int v = 0; v < N; ++v) {
    for (int u = 0; u < N; ++u) {
      const size_t p = static_cast<size_t>(v) * N + u;
      first_tap_[p] = static_cast<uint32_t>(taps_.size());
      if (inFootprint(u, v)) {
        tap_count_[p] = kFootprint;
        observed_.at<uint8_t>(v, u) = kMaskUnobserved;
        continue;
      }
      const Candidate* const cand = all.data() + first_candidate[p];
      const size_t n_cand = first_candidate[p + 1] - first_candidate[p];
      if (n_cand == 0) {
        observed_.at<uint8_t>(v, u) = kMaskUnobserved;
        continue;
      }
      blend.clear();
      if (options.seam == SeamBlend::kBand) {
        // Each camera by its place against its region's edge, 1 inside beyond half the band, 1/2
        // on the edge, 0 outside beyond half the band (a smoothstep), times its feather (so that
        // it also fades where its image ends); the two largest, normalised. Both sides of a seam
        // compute the same two weights, so there is no step across it.
        const double half_band = 0.5 * options.seam_band_m;
        double raw[kMaxCamerasPerPixel] = {0.0, 0.0};
        size_t pick[kMaxCamerasPerPixel] = {0, 0};
        for (size_t k = 0; k < n_cand; ++k) {
          const double s_m = signed_m[static_cast<size_t>(cand[k].camera)].at<float>(v, u);
          const double w = half_band > 0.0 ? smoothstep01(0.5 + 0.5 * s_m / half_band) * cand[k].feather
                                           : (s_m > 0.0 ? 1.0 : 0.0);
          if (w > raw[0]) {
            raw[1] = raw[0], pick[1] = pick[0];
            raw[0] = w, pick[0] = k;
          } else if (w > raw[1]) {
            raw[1] = w, pick[1] = k;
          }
        }
        const double sum = raw[0] + raw[1];
        if (!(raw[1] > 0.0) || raw[1] / sum < options.min_weight) {
          blend.push_back({cand[pick[0]].camera, cand[pick[0]].px, 1.0});
        } else {
          blend.push_back({cand[pick[0]].camera, cand[pick[0]].px, raw[0] / sum});
          blend.push_back({cand[pick[1]].camera, cand[pick[1]].px, raw[1] / sum});
        }
      } else {
        // The resolution-weighted cross-fade: the two largest weights, normalised.
        const size_t n = std::min<size_t>(n_cand, kMaxCamerasPerPixel);
        double sum = 0.0;
        for (size_t k = 0; k < n; ++k) sum += cand[k].weight;
        size_t kept = n;
        while (kept > 1 && cand[kept - 1].weight / sum < options.min_weight) sum -= cand[--kept].weight;
        for (size_t k = 0; k < kept; ++k) blend.push_back({cand[k].camera, cand[k].px, cand[k].weight / sum});
      }
      tap_count_[p] = static_cast<uint8_t>(blend.size());

      // Fixed-point weights: all 4 * n bilinear-blend weights of the pixel, rounded, with the
      // rounding residue given to the largest so that they sum to exactly 1 << kQ.
      double wd[4 * kSlots];
      uint32_t* const code = &slot_code_[p * kSlots];
      uint16_t* const weight = &slot_weight_[p * kSlots * 4];
      long label_w[kSlots];  // Q15 blend weights
      int corner[kSlots];    // the nearest of the four pixels: right + 2 * lower
      for (size_t k = 0; k < blend.size(); ++k) {
        const BlendTap& c = blend[k];
        const CameraInfo& cam = cameras_[c.camera];
        const double bw = c.weight;
        int x0 = static_cast<int>(std::floor(c.px.x()));
        int y0 = static_cast<int>(std::floor(c.px.y()));
        x0 = std::min(x0, cam.width - 2);
        y0 = std::min(y0, cam.height - 2);
        const double fx = c.px.x() - x0, fy = c.px.y() - y0;
        wd[4 * k] = bw * (1 - fx) * (1 - fy);
        wd[4 * k + 1] = bw * fx * (1 - fy);
        wd[4 * k + 2] = bw * (1 - fx) * fy;
        wd[4 * k + 3] = bw * fx * fy;
        code[k] = static_cast<uint32_t>(static_cast<size_t>(y0) * cam.width + x0) |
                  (static_cast<uint32_t>(c.camera) << kCameraShift);
        // The nearest pixel is one of the four: x0 <= px < x0 + 1 (px = x0 + 1 at the last column).
        const int xn = std::clamp(static_cast<int>(std::lround(c.px.x())), 0, cam.width - 1);
        const int yn = std::clamp(static_cast<int>(std::lround(c.px.y())), 0, cam.height - 1);
        VILIVO_CHECK(xn - x0 >= 0 && xn - x0 <= 1 && yn - y0 >= 0 && yn - y0 <= 1);
        corner[k] = (xn - x0) | ((yn - y0) << 1);
        label_w[k] = std::lround(bw * 32768.0);
      }
      // Every camera that sees the pixel: the blended ones first, then the others (weight 0).
      for (const BlendTap& b : blend) taps_.push_back({b.camera, b.px, b.weight});
      for (size_t k = 0; k < n_cand; ++k) {
        bool blended = false;
        for (const BlendTap& b : blend) blended |= b.camera == cand[k].camera;
        if (!blended) taps_.push_back({cand[k].camera, cand[k].px, 0.0});
      }
      const size_t n_wd = 4 * blend.size();
      int wi[4 * kSlots];
      int total = 0;
      size_t largest = 0;
      for (size_t i = 0; i < n_wd; ++i) {
        wi[i] = static_cast<int>(std::lround(wd[i] * (1 << kQ)));
        total += wi[i];
        if (wd[i] > wd[largest]) largest = i;
      }
      wi[largest] += (1 << kQ) - total;
      // The labels' verdict, 2 * (weight of the free taps) > (weight of all taps), only compares
      // the two taps' Q15 weights: each tap's rank among them, 2 above the other, 1 level, 0
      // below (2 for a single tap), decides it the same way.
      static_assert(kMaxCamerasPerPixel == 2);
      for (size_t k = 0; k < blend.size(); ++k) {
        const long other = blend.size() == 2 ? label_w[1 - k] : 0;
        const uint32_t rank = label_w[k] > other ? 2 : label_w[k] == other ? 1 : 0;
        code[k] |= (rank << kRankShift) | (static_cast<uint32_t>(corner[k]) << kCornerShift);
        // Stored by column: top-left, bottom-left, top-right, bottom-right.
        for (int j = 0; j < 4; ++j) weight[4 * k + j] = static_cast<uint16_t>(wi[4 * k + (j % 2) * 2 + j / 2]);
      }
      // A single tap's empty second slot reads the same pixels, with zero weights and rank.
      for (size_t k = blend.size(); k < kSlots; ++k) code[k] = code[0] & ~(3u << kRankShift);
    }
  }
  first_tap_.back() = static_cast<uint32_t>(taps_.size());
}

bool SurroundView::inFootprint(int u, int v) const {
  const Eigen::Vector2d p = grid_.pixelToBase(Eigen::Vector2d(u, v));
  return p.x() >= -vehicle_.rear_overhang && p.x() <= vehicle_.length - vehicle_.rear_overhang &&
         std::abs(p.y()) <= 0.5 * vehicle_.width;
}

std::vector<SurroundView::Tap> SurroundView::taps(int u, int v) const {
  std::vector<Tap> t = views(u, v);
  t.erase(std::find_if(t.begin(), t.end(), [](const Tap& x) { return x.weight == 0.0; }), t.end());
  return t;
}

std::vector<SurroundView::Tap> SurroundView::views(int u, int v) const {
  VILIVO_CHECK(u >= 0 && v >= 0 && u < size() && v < size());
  const size_t p = static_cast<size_t>(v) * size() + u;
  return std::vector<Tap>(taps_.begin() + first_tap_[p], taps_.begin() + first_tap_[p + 1]);
}

namespace {

// Checks one frame's per-camera inputs and makes each continuous (a copy only where it is not).
template <class Check>
void continuousInputs(const std::vector<cv::Mat>& in, size_t cameras, std::vector<cv::Mat>* copies,
                      const uint8_t** data, Check&& check) {
  VILIVO_CHECK(in.size() == cameras);
  for (size_t i = 0; i < in.size(); ++i) {
    check(i, in[i]);
    if (in[i].isContinuous()) {
      data[i] = in[i].data;
    } else {
      copies->push_back(in[i].clone());
      data[i] = copies->back().data;
    }
  }
}

}  // namespace

namespace {

cv::Mat* sized(cv::Mat* m, int n, int type) {
  if (m->rows != n || m->cols != n || m->type() != type || !m->isContinuous()) m->create(n, n, type);
  return m;
}

}  // namespace

void SurroundView::render(const std::vector<cv::Mat>& images, const std::vector<cv::Mat>& labels,
                          const std::array<bool, 256>& free_class, cv::Mat* out, cv::Mat* label_mask) const {
  Walk w;
  std::vector<cv::Mat> copies;  // of inputs that are not continuous
  const bool with_images = out != nullptr, with_labels = label_mask != nullptr;
  if (with_images) {
    continuousInputs(images, cameras_.size(), &copies, w.image, [&](size_t i, const cv::Mat& im) {
      VILIVO_CHECK_MSG(im.type() == CV_8UC3 && im.cols == cameras_[i].width && im.rows == cameras_[i].height,
                       "camera " << cameras_[i].name << ": expected a " << cameras_[i].width << "x"
                                 << cameras_[i].height << " CV_8UC3 image");
    });
    for (size_t i = 0; i < cameras_.size(); ++i) w.stride[i] = static_cast<size_t>(cameras_[i].width) * 3;
    sized(out, size(), CV_8UC3);
  }
  if (with_labels) {
    continuousInputs(labels, cameras_.size(), &copies, w.label, [&](size_t i, const cv::Mat& im) {
      VILIVO_CHECK_MSG(im.type() == CV_8UC1 && im.cols == cameras_[i].width && im.rows == cameras_[i].height,
                       "camera " << cameras_[i].name << ": expected a " << cameras_[i].width << "x"
                                 << cameras_[i].height << " CV_8UC1 label image");
    });
    for (int c = 0; c < 256; ++c) w.free_bits[c] = free_class[c] ? ~0u : 0u;
    for (size_t i = 0; i < cameras_.size(); ++i)
      for (int c = 0; c < 4; ++c) w.corner_delta[4 * i + c] = (c & 1) + (c >> 1) * cameras_[i].width;
    sized(label_mask, size(), CV_8UC1);
  }
  w.tap_count = tap_count_.data();
  w.slot_code = slot_code_.data();
  w.slot_weight = slot_weight_.data();
  w.pixels = static_cast<size_t>(size()) * size();
  for (int c = 0; c < 3; ++c) {
    w.footprint_colour[c] = options_.footprint_colour[c];
    w.unobserved_colour[c] = options_.unobserved_colour[c];
  }
  internal::walkSurroundView(w, with_images ? out->data : nullptr, with_labels ? label_mask->data : nullptr);
}

void SurroundView::render(const std::vector<cv::Mat>& images, cv::Mat* out) const {
  VILIVO_CHECK(out);
  render(images, {}, {}, out, nullptr);
}

cv::Mat SurroundView::render(const std::vector<cv::Mat>& images) const {
  cv::Mat out;
  render(images, &out);
  return out;
}

cv::Mat SurroundView::labelsToMask(const std::vector<cv::Mat>& labels,
                                   const std::array<bool, 256>& free_class) const {
  cv::Mat out;
  render({}, labels, free_class, nullptr, &out);
  return out;
}

}  // namespace vilivo
