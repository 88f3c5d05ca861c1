#include "vilivo/frontend/surround_view.h"

#include <emmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vilivo/core/error.h"

namespace vilivo {

namespace {

constexpr int kQ = 14;  // fixed-point bits of the bilinear-blend weights
constexpr uint8_t kFootprint = 0xFF;  // tap_count_ marker
// Taps ahead whose source pixels render() asks the cache for.
constexpr ptrdiff_t kPrefetchTaps = 64;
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

SurroundView::SurroundView(const Rig& rig, const SurroundViewOptions& options)
    : grid_(rig.vehicle.footprintCentre(), options.size, options.extent_m),
      options_(options),
      vehicle_(rig.vehicle) {
  for (const char* name : kSurroundCameras)
    VILIVO_CHECK_MSG(rig.find(name), "the surround view needs a camera named " << name);
  VILIVO_CHECK(rig.cameras.size() <= (1u << kCameraBits));
  for (const RigCamera& c : rig.cameras) {
    cameras_.push_back({c.name, c.model->width(), c.model->height()});
    VILIVO_CHECK(static_cast<uint64_t>(c.model->width()) * c.model->height() * 3 <
                 (1ULL << kOffsetBits));
  }

  const int N = grid_.size();
  tap_count_.assign(static_cast<size_t>(N) * N, 0);
  first_tap_.assign(static_cast<size_t>(N) * N + 1, 0);
  observed_ = cv::Mat(N, N, CV_8UC1, cv::Scalar(kMaskFree));

  std::vector<Eigen::Isometry3d> T_C_B;
  for (const RigCamera& c : rig.cameras) T_C_B.push_back(c.T_B_C.inverse());

  struct Candidate {
    int camera;
    Eigen::Vector2d px;
    double weight;
  };
  std::vector<Candidate> cand;
  for (int v = 0; v < N; ++v) {
    for (int u = 0; u < N; ++u) {
      const size_t p = static_cast<size_t>(v) * N + u;
      first_tap_[p] = static_cast<uint32_t>(taps_.size());
      if (inFootprint(u, v)) {
        tap_count_[p] = kFootprint;
        observed_.at<uint8_t>(v, u) = kMaskUnobserved;
        continue;
      }
      const Eigen::Vector2d g = grid_.pixelToBase(Eigen::Vector2d(u, v));
      const Eigen::Vector3d p_B(g.x(), g.y(), 0.0);
      cand.clear();
      for (size_t ci = 0; ci < rig.cameras.size(); ++ci) {
        const CameraModel& m = *rig.cameras[ci].model;
        const Eigen::Vector3d p_C = T_C_B[ci] * p_B;
        Eigen::Vector2d px;
        CameraModel::Jacobian23 J;
        if (!m.project(p_C, &px, &J)) continue;
        // Bilinear interpolation needs the pixel and its right and lower neighbours.
        if (!(px.x() >= 0.0 && px.y() >= 0.0 && px.x() <= m.width() - 1.0 &&
              px.y() <= m.height() - 1.0))
          continue;
        // Ground resolution: |det| of d px / d (x, y) on the ground, pixels^2 per m^2.
        Eigen::Matrix<double, 3, 2> G;
        G.col(0) = T_C_B[ci].linear().col(0);
        G.col(1) = T_C_B[ci].linear().col(1);
        const double res2 = std::abs((J * G).determinant());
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
        if (w > 0.0 && std::isfinite(w)) cand.push_back({static_cast<int>(ci), px, w});
      }
      std::sort(cand.begin(), cand.end(),
                [](const Candidate& a, const Candidate& b) { return a.weight > b.weight; });
      if (cand.size() > kMaxCamerasPerPixel) cand.resize(kMaxCamerasPerPixel);
      double sum = 0.0;
      for (const Candidate& c : cand) sum += c.weight;
      while (cand.size() > 1 && cand.back().weight / sum < options_.min_weight) {
        sum -= cand.back().weight;
        cand.pop_back();
      }
      if (cand.empty()) {
        observed_.at<uint8_t>(v, u) = kMaskUnobserved;
        continue;
      }
      tap_count_[p] = static_cast<uint8_t>(cand.size());

      // Fixed-point weights: all 4 * n bilinear-blend weights of the pixel, rounded, with the
      // rounding residue given to the largest so that they sum to exactly 1 << kQ.
      std::vector<double> wd;
      std::vector<PackedTap> pt(cand.size());
      for (size_t k = 0; k < cand.size(); ++k) {
        const Candidate& c = cand[k];
        const CameraInfo& cam = cameras_[c.camera];
        const double bw = c.weight / sum;
        int x0 = static_cast<int>(std::floor(c.px.x()));
        int y0 = static_cast<int>(std::floor(c.px.y()));
        x0 = std::min(x0, cam.width - 2);
        y0 = std::min(y0, cam.height - 2);
        const double fx = c.px.x() - x0, fy = c.px.y() - y0;
        wd.push_back(bw * (1 - fx) * (1 - fy));
        wd.push_back(bw * fx * (1 - fy));
        wd.push_back(bw * (1 - fx) * fy);
        wd.push_back(bw * fx * fy);
        pt[k].code = static_cast<uint32_t>((static_cast<size_t>(y0) * cam.width + x0) * 3) |
                     (static_cast<uint32_t>(c.camera) << kOffsetBits);

        LabelTap lt;
        const int xn = std::clamp(static_cast<int>(std::lround(c.px.x())), 0, cam.width - 1);
        const int yn = std::clamp(static_cast<int>(std::lround(c.px.y())), 0, cam.height - 1);
        lt.offset = static_cast<uint32_t>(static_cast<size_t>(yn) * cam.width + xn);
        lt.weight = static_cast<uint16_t>(std::lround(bw * 32768.0));
        lt.camera = static_cast<uint8_t>(c.camera);
        label_taps_.push_back(lt);
        taps_.push_back({c.camera, c.px, bw});
      }
      std::vector<int> wi(wd.size());
      int total = 0;
      size_t largest = 0;
      for (size_t i = 0; i < wd.size(); ++i) {
        wi[i] = static_cast<int>(std::lround(wd[i] * (1 << kQ)));
        total += wi[i];
        if (wd[i] > wd[largest]) largest = i;
      }
      wi[largest] += (1 << kQ) - total;
      for (size_t k = 0; k < cand.size(); ++k) {
        for (int j = 0; j < 4; ++j) pt[k].w[j] = static_cast<uint16_t>(wi[4 * k + j]);
        packed_.push_back(pt[k]);
      }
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
  VILIVO_CHECK(u >= 0 && v >= 0 && u < size() && v < size());
  const size_t p = static_cast<size_t>(v) * size() + u;
  return std::vector<Tap>(taps_.begin() + first_tap_[p], taps_.begin() + first_tap_[p + 1]);
}

void SurroundView::render(const std::vector<cv::Mat>& images, cv::Mat* out) const {
  VILIVO_CHECK(images.size() == cameras_.size());
  std::vector<cv::Mat> continuous;  // only for images that are not continuous
  const uint8_t* base[1 << kCameraBits];
  size_t stride[1 << kCameraBits];
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Mat& im = images[i];
    VILIVO_CHECK_MSG(im.type() == CV_8UC3 && im.cols == cameras_[i].width &&
                         im.rows == cameras_[i].height,
                     "camera " << cameras_[i].name << ": expected a " << cameras_[i].width << "x"
                               << cameras_[i].height << " CV_8UC3 image");
    if (im.isContinuous()) {
      base[i] = im.data;
    } else {
      continuous.push_back(im.clone());
      base[i] = continuous.back().data;
    }
    stride[i] = static_cast<size_t>(cameras_[i].width) * 3;
  }
  const int N = size();
  if (out->rows != N || out->cols != N || out->type() != CV_8UC3 || !out->isContinuous())
    out->create(N, N, CV_8UC3);
  uint8_t* dst = out->data;
  const PackedTap* t = packed_.data();
  const PackedTap* const t_end = t + packed_.size();
  const uint8_t* count = tap_count_.data();
  const cv::Vec3b fp = options_.footprint_colour, un = options_.unobserved_colour;
  const size_t n_px = static_cast<size_t>(N) * N;
  const __m128i zero = _mm_setzero_si128(), half = _mm_set1_epi32(1 << (kQ - 1));
  // The six bytes of two neighbouring BGR pixels as 16-bit lanes (no byte read past them).
  auto pixelPair = [zero](const uint8_t* s) {
    uint32_t lo;
    uint16_t hi;
    std::memcpy(&lo, s, 4);
    std::memcpy(&hi, s + 4, 2);
    return _mm_unpacklo_epi8(_mm_insert_epi16(_mm_cvtsi32_si128(static_cast<int>(lo)), hi, 2), zero);
  };
  for (size_t p = 0; p < n_px; ++p, dst += 3) {
    const uint8_t n = count[p];
    if (n == 0 || n == kFootprint) {
      const cv::Vec3b& c = n == 0 ? un : fp;
      dst[0] = c[0];
      dst[1] = c[1];
      dst[2] = c[2];
      continue;
    }
    // Per tap, the bilinear sum of each channel in 32-bit lanes: the top and bottom rows
    // interleaved, [B0 B0' G0 G0' R0 R0' B1 B1'] and [G1 G1' R1 R1' 0...], times the weights
    // [w0 w2 w0 w2 w0 w2 w1 w3] and [w1 w3 w1 w3 0...] in pairs (pmaddwd), then the right
    // pixel's B moved to lane 0 and its G, R to lanes 1, 2.
    __m128i acc = half;
    for (uint8_t k = 0; k < n; ++k, ++t) {
      const uint32_t cam = t->code >> kOffsetBits;
      const uint8_t* s = base[cam] + (t->code & ((1u << kOffsetBits) - 1));
      if (t + kPrefetchTaps < t_end) {
        const PackedTap* f = t + kPrefetchTaps;
        const uint8_t* fs = base[f->code >> kOffsetBits] + (f->code & ((1u << kOffsetBits) - 1));
        _mm_prefetch(reinterpret_cast<const char*>(fs), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(fs + stride[f->code >> kOffsetBits]), _MM_HINT_T0);
      }
      const __m128i top = pixelPair(s), bottom = pixelPair(s + stride[cam]);
      const __m128i w = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(t->w));
      const __m128i w_lo = _mm_unpacklo_epi64(_mm_shufflelo_epi16(w, _MM_SHUFFLE(2, 0, 2, 0)),
                                              _mm_shufflelo_epi16(w, _MM_SHUFFLE(3, 1, 2, 0)));
      const __m128i w_hi = _mm_move_epi64(_mm_shufflelo_epi16(w, _MM_SHUFFLE(3, 1, 3, 1)));
      const __m128i a = _mm_madd_epi16(_mm_unpacklo_epi16(top, bottom), w_lo);  // b0 g0 r0 b1
      const __m128i b = _mm_madd_epi16(_mm_unpackhi_epi16(top, bottom), w_hi);  // g1 r1 0 0
      acc = _mm_add_epi32(acc, _mm_add_epi32(a, _mm_or_si128(_mm_srli_si128(a, 12), _mm_slli_si128(b, 4))));
    }
    const __m128i v = _mm_srli_epi32(acc, kQ);
    const uint32_t bgr = static_cast<uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(_mm_packs_epi32(v, zero), zero)));
    std::memcpy(dst, &bgr, 3);
  }
}

cv::Mat SurroundView::render(const std::vector<cv::Mat>& images) const {
  cv::Mat out;
  render(images, &out);
  return out;
}

cv::Mat SurroundView::labelsToMask(const std::vector<cv::Mat>& labels,
                                   const std::array<bool, 256>& free_class) const {
  VILIVO_CHECK(labels.size() == cameras_.size());
  std::vector<cv::Mat> cont(labels.size());
  for (size_t i = 0; i < labels.size(); ++i) {
    VILIVO_CHECK_MSG(labels[i].type() == CV_8UC1 && labels[i].cols == cameras_[i].width &&
                         labels[i].rows == cameras_[i].height,
                     "camera " << cameras_[i].name << ": expected a " << cameras_[i].width << "x"
                               << cameras_[i].height << " CV_8UC1 label image");
    cont[i] = labels[i].isContinuous() ? labels[i] : labels[i].clone();
  }
  std::array<const uint8_t*, 1 << kCameraBits> base{};
  for (size_t i = 0; i < cont.size(); ++i) base[i] = cont[i].data;
  const int N = size();
  cv::Mat out(N, N, CV_8UC1);
  uint8_t* dst = out.data;
  // All ones for a free class: the verdicts are summed without a branch.
  std::array<uint32_t, 256> free_bits;
  for (int c = 0; c < 256; ++c) free_bits[c] = free_class[c] ? ~0u : 0u;
  const LabelTap* t = label_taps_.data();
  const LabelTap* const t_end = t + label_taps_.size();
  const size_t n_px = static_cast<size_t>(N) * N;
  for (size_t p = 0; p < n_px; ++p) {
    const uint8_t n = tap_count_[p];
    if (n == 0 || n == kFootprint) {
      dst[p] = kMaskUnobserved;
      continue;
    }
    uint32_t free_w = 0, all_w = 0;
    for (uint8_t k = 0; k < n; ++k, ++t) {
      if (t + kPrefetchTaps < t_end)
        _mm_prefetch(reinterpret_cast<const char*>(base[t[kPrefetchTaps].camera] + t[kPrefetchTaps].offset),
                     _MM_HINT_T0);
      all_w += t->weight;
      free_w += t->weight & free_bits[base[t->camera][t->offset]];
    }
    dst[p] = static_cast<uint8_t>(-static_cast<int>(2 * free_w > all_w));  // kMaskFree or kMaskObstacle
  }
  return out;
}

}  // namespace vilivo
