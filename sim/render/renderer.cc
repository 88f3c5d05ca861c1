#include "sim/render/renderer.h"

#include <embree3/rtcore.h>
#include <immintrin.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include "vilivo/core/avx512.h"
#include "sim/render/embree_scene.h"
#include "sim/render/fisheye_rays.h"
#include "sim/render/sse.h"
#include "sim/render/texture.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

constexpr int kPacket = 16;         // rays per Embree packet: a 4 x 4 block of pixels
constexpr int kTileWidth = 16;      // a work item: four packets side by side, 16 x 4 pixels,
                                    // whose rays lie one after the other in CameraRays
static_assert(kPacket <= SensorModel::Pixels::kMax, "a packet is one sensor batch");
constexpr float kInvPi = 0.318309886f;
constexpr float kPi = 3.14159265f;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Steps with an AVX-512 twin (sixteen lanes at a time) are members marked VILIVO_AVX512
// (vilivo/core/avx512.h), called only where Impl::avx512.

// sse.h's helpers, sixteen lanes wide. (GCC 12 warns on _mm512_sqrt_ps, bug 105593: the masked
// square root with every lane set is the same instruction.)
VILIVO_AVX512 inline __m512 dot3(__m512 a0, __m512 a1, __m512 a2, __m512 b0, __m512 b1, __m512 b2) {
  return _mm512_add_ps(_mm512_mul_ps(a0, b0), _mm512_add_ps(_mm512_mul_ps(a1, b1), _mm512_mul_ps(a2, b2)));
}
VILIVO_AVX512 inline __m512 select(__mmask16 mask, __m512 a, __m512 b) { return _mm512_mask_blend_ps(mask, b, a); }
VILIVO_AVX512 inline __mmask16 mask16(const bool* b) {
  const __m128i bytes = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b));
  return _mm_test_epi8_mask(bytes, bytes);
}
VILIVO_AVX512 inline __m512 sqrt16(__m512 x) { return _mm512_maskz_sqrt_ps(0xFFFF, x); }

// A textured lane's sampler key, by which texture batches group lanes: texture << 4 | wrap_s << 2
// | wrap_t.
int samplerKey(const Material& m) {
  return m.base_colour_texture << 4 | static_cast<int>(m.wrap_s) << 2 | static_cast<int>(m.wrap_t);
}
int samplerTexture(int key) { return key >> 4; }
WrapMode samplerWrapS(int key) { return static_cast<WrapMode>((key >> 2) & 3); }
WrapMode samplerWrapT(int key) { return static_cast<WrapMode>(key & 3); }

// Denormals make traversal slow; Embree wants them flushed in every tracing thread.
struct FlushDenormals {
  FlushDenormals() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
};

// The lamps that light a point, found through a horizontal grid of cells a quarter of the
// largest range wide: each cell lists every lamp whose range reaches into it, as columns
// (position, squared range, intensity) padded to a multiple of four, tested four at a time in
// SSE. A garage pixel meets about a dozen candidates and is lit by about nine.
class LampGrid {
 public:
  // The strongest lamps at a point, strongest first, for shadow rays.
  struct Strongest {
    int count = 0;
    float strength[8];  // irradiance summed over R, G, B
    Eigen::Vector3f irradiance[8], direction[8];
    float distance[8];
  };

  LampGrid(const std::vector<PointLight>& lamps, float default_radius) : lamps_(lamps) {
    if (lamps.empty()) return;
    std::vector<float> radius(lamps.size());
    float max_r = 0.0f;
    lo_ = Eigen::Vector2f::Constant(kInf);
    Eigen::Vector2f hi = Eigen::Vector2f::Constant(-kInf);
    for (size_t i = 0; i < lamps.size(); ++i) {
      radius[i] = lamps[i].range > 0.0f ? lamps[i].range : default_radius;
      max_r = std::max(max_r, radius[i]);
      lo_ = lo_.cwiseMin(lamps[i].position.head<2>() - Eigen::Vector2f::Constant(radius[i]));
      hi = hi.cwiseMax(lamps[i].position.head<2>() + Eigen::Vector2f::Constant(radius[i]));
    }
    cell_ = std::max(0.25f * max_r, 0.5f);
    nx_ = static_cast<int>((hi.x() - lo_.x()) / cell_) + 1;
    ny_ = static_cast<int>((hi.y() - lo_.y()) / cell_) + 1;
    cells_.resize(static_cast<size_t>(nx_) * ny_);
    for (int cy = 0; cy < ny_; ++cy)
      for (int cx = 0; cx < nx_; ++cx) {
        const Eigen::Vector2f c_lo = lo_ + cell_ * Eigen::Vector2f(cx, cy);
        const Eigen::Vector2f c_hi = c_lo + Eigen::Vector2f::Constant(cell_);
        Cell& cell = cells_[static_cast<size_t>(cy) * nx_ + cx];
        cell.first = x_.size();
        for (size_t i = 0; i < lamps.size(); ++i) {
          // The lamp's range meets the cell where the cell's nearest point to it is in range.
          const Eigen::Vector2f q = lamps[i].position.head<2>().cwiseMax(c_lo).cwiseMin(c_hi);
          if ((q - lamps[i].position.head<2>()).norm() > radius[i] * 1.001f + 1e-3f) continue;
          push(lamps[i], radius[i], static_cast<int>(i));
        }
        while ((x_.size() - cell.first) % 4) push(PointLight{}, -1.0f, -1);  // never in range
        cell.count = x_.size() - cell.first;
      }
  }

  // Adds to *total the irradiance of every lamp whose range covers p and whose light meets the
  // front of both the shading normal n and the geometric normal ng, and keeps the `keep`
  // strongest of them (at most 8) in *strongest.
  void light(const Eigen::Vector3f& p, const Eigen::Vector3f& n, const Eigen::Vector3f& ng, int keep,
             Eigen::Vector3f* total, Strongest* strongest) const {
    strongest->count = 0;
    if (cells_.empty()) return;
    const float fx = (p.x() - lo_.x()) / cell_, fy = (p.y() - lo_.y()) / cell_;
    if (!(fx >= 0.0f && fy >= 0.0f && fx < nx_ && fy < ny_)) return;  // beyond every range
    const Cell& cell = cells_[static_cast<size_t>(static_cast<int>(fy)) * nx_ + static_cast<int>(fx)];
    const __m128 px = _mm_set1_ps(p.x()), py = _mm_set1_ps(p.y()), pz = _mm_set1_ps(p.z());
    const __m128 nx = _mm_set1_ps(n.x()), ny = _mm_set1_ps(n.y()), nz = _mm_set1_ps(n.z());
    const __m128 gx = _mm_set1_ps(ng.x()), gy = _mm_set1_ps(ng.y()), gz = _mm_set1_ps(ng.z());
    const __m128 zero = _mm_setzero_ps(), tiny = _mm_set1_ps(1e-8f), one = _mm_set1_ps(1.0f);
    __m128 sum_r = zero, sum_g = zero, sum_b = zero;
    for (size_t i = cell.first; i < cell.first + cell.count; i += 4) {
      const __m128 dx = _mm_sub_ps(_mm_load_ps(&x_[i]), px);
      const __m128 dy = _mm_sub_ps(_mm_load_ps(&y_[i]), py);
      const __m128 dz = _mm_sub_ps(_mm_load_ps(&z_[i]), pz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      __m128 ok = _mm_and_ps(_mm_cmplt_ps(d2, _mm_load_ps(&r2_[i])), _mm_cmpge_ps(d2, tiny));
      if (!_mm_movemask_ps(ok)) continue;
      const __m128 dist = _mm_sqrt_ps(d2);
      const __m128 inv = _mm_div_ps(one, dist);
      const __m128 lx = _mm_mul_ps(dx, inv), ly = _mm_mul_ps(dy, inv), lz = _mm_mul_ps(dz, inv);
      const __m128 c = _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, lx), _mm_mul_ps(ny, ly)), _mm_mul_ps(nz, lz));
      const __m128 cg = _mm_add_ps(_mm_add_ps(_mm_mul_ps(gx, lx), _mm_mul_ps(gy, ly)), _mm_mul_ps(gz, lz));
      ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpgt_ps(c, zero), _mm_cmpgt_ps(cg, zero)));
      if (!_mm_movemask_ps(ok)) continue;
      const __m128 w = _mm_and_ps(ok, _mm_div_ps(c, d2));  // cos / d^2, 0 where unlit
      sum_r = _mm_add_ps(sum_r, _mm_mul_ps(w, _mm_load_ps(&ir_[i])));
      sum_g = _mm_add_ps(sum_g, _mm_mul_ps(w, _mm_load_ps(&ig_[i])));
      sum_b = _mm_add_ps(sum_b, _mm_mul_ps(w, _mm_load_ps(&ib_[i])));
      if (keep <= 0) continue;
      // Lanes stronger than the weakest kept (or any, while fewer are kept).
      const __m128 strength = _mm_mul_ps(w, _mm_load_ps(&isum_[i]));
      const float floor_strength = strongest->count < keep ? 0.0f : strongest->strength[keep - 1];
      const int better = _mm_movemask_ps(_mm_and_ps(ok, _mm_cmpgt_ps(strength, _mm_set1_ps(floor_strength))));
      if (!better) continue;
      alignas(16) float S[4], W[4], L[3][4], D[4];
      _mm_store_ps(S, strength);
      _mm_store_ps(W, w);
      _mm_store_ps(L[0], lx);
      _mm_store_ps(L[1], ly);
      _mm_store_ps(L[2], lz);
      _mm_store_ps(D, dist);
      for (int k = 0; k < 4; ++k) {
        if (!(better & (1 << k))) continue;
        if (strongest->count == keep && !(S[k] > strongest->strength[keep - 1])) continue;
        // Insert in strength order (ties: the earlier lamp first); the weakest drops out.
        int at = std::min(strongest->count, keep - 1);
        while (at > 0 && strongest->strength[at - 1] < S[k]) {
          strongest->strength[at] = strongest->strength[at - 1];
          strongest->irradiance[at] = strongest->irradiance[at - 1];
          strongest->direction[at] = strongest->direction[at - 1];
          strongest->distance[at] = strongest->distance[at - 1];
          --at;
        }
        const int lamp = lamp_[i + k];
        strongest->strength[at] = S[k];
        strongest->irradiance[at] = W[k] * lamps_[lamp].intensity;
        strongest->direction[at] = Eigen::Vector3f(L[0][k], L[1][k], L[2][k]);
        strongest->distance[at] = D[k];
        strongest->count = std::min(strongest->count + 1, keep);
      }
    }
    *total += Eigen::Vector3f(horizontalSum(sum_r), horizontalSum(sum_g), horizontalSum(sum_b));
  }

 private:
  struct Cell {
    size_t first = 0, count = 0;  // columns, a multiple of four
  };
  template <typename T>
  using Aligned = std::vector<T, Eigen::aligned_allocator<T>>;

  static float horizontalSum(__m128 v) {
    alignas(16) float f[4];
    _mm_store_ps(f, v);
    return (f[0] + f[1]) + (f[2] + f[3]);
  }

  void push(const PointLight& L, float radius, int lamp) {
    x_.push_back(L.position.x());
    y_.push_back(L.position.y());
    z_.push_back(L.position.z());
    r2_.push_back(radius < 0.0f ? -1.0f : radius * radius);
    ir_.push_back(L.intensity.x());
    ig_.push_back(L.intensity.y());
    ib_.push_back(L.intensity.z());
    isum_.push_back(L.intensity.sum());
    lamp_.push_back(lamp);
  }

  const std::vector<PointLight>& lamps_;
  std::vector<Cell> cells_;
  Aligned<float> x_, y_, z_, r2_, ir_, ig_, ib_, isum_;
  std::vector<int> lamp_;
  Eigen::Vector2f lo_ = Eigen::Vector2f::Zero();
  float cell_ = 1.0f;
  int nx_ = 0, ny_ = 0;
};

// One 4 x 4 block of pixels, traced and shaded together. The shading keeps Embree's layout, one
// array of 16 lanes per quantity, so that each step is a loop over lanes that the compiler runs
// four pixels at a time; only what a hit indexes (mesh data, texels, lamps) is gathered lane by
// lane. Sums of three products are written as Eigen's dot() adds them, x0 + (x1 + x2).
struct Packet {
  static constexpr int kMaxLights = 1 + 8;  // the sun and the shadowed lamps
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[kPacket];
  int x[kPacket], y[kPacket];
  alignas(16) float ddx[3][kPacket], ddy[3][kPacket];  // bearing change per pixel step, world
  // What the ray found. `lit`: a surface to shade (a hit, not the sky).
  bool lit[kPacket];
  uint8_t label[kPacket];
  alignas(16) float p[3][kPacket];    // the hit point, world
  alignas(16) float n[3][kPacket];    // shading normal, facing the camera
  alignas(16) float ng[3][kPacket];   // geometric normal, facing the camera
  alignas(16) float albedo[3][kPacket];
  alignas(16) float radiance[3][kPacket];    // emission, and the sky where the ray escapes
  alignas(16) float irradiance[3][kPacket];  // the light that needs no shadow ray
  // Light that reaches the point if the shadow ray to its source is free.
  int lights[kPacket];
  alignas(16) float light_e[kMaxLights][3][kPacket];
  alignas(16) float light_dir[kMaxLights][3][kPacket];  // unit, towards the light
  alignas(16) float light_dist[kMaxLights][kPacket];
  bool visible[kMaxLights][kPacket];
  // The lanes that sample one texture with one wrap mode: addressed by surface(), which
  // prefetches their texels, summed by albedo().
  struct TextureBatch {
    int texture, lanes, lane[kPacket];
    MipTexture::Footprint16 footprint;
  };
  TextureBatch batches[kPacket];
  int n_batches = 0;
};

}  // namespace

struct Renderer::Impl {
  const Scene& scene;
  EmbreeScene bvh;
  std::vector<MipTexture> textures;
  // The primary rays of each distinct lens; cameras with the same lens (as a production rig's
  // four usually are) share a table, which then stays in the caches a quarter as long.
  std::vector<CameraRays> rays;
  std::vector<size_t> camera_rays;  // of each camera, an index into rays
  LampGrid lamps;
  bool avx512;  // shade with the AVX-512 code: RenderOptions::allow_avx512 and the CPU has it

  Impl(const Scene& s, const Rig& rig, float lamp_radius, bool allow_avx512)
      : scene(s), bvh(s), lamps(s.lamps, lamp_radius), avx512(allow_avx512 && cpuHasAvx512()) {
    textures.reserve(s.textures.size());
    for (const TextureImage& t : s.textures) textures.emplace_back(t);
    const auto same_lens = [](const CameraModel& a, const CameraModel& b) {
      return a.modelName() == b.modelName() && a.params() == b.params() && a.width() == b.width() &&
             a.height() == b.height() && a.maxTheta() == b.maxTheta();
    };
    for (size_t c = 0; c < rig.cameras.size(); ++c) {
      size_t same = 0;
      while (same < c && !same_lens(*rig.cameras[same].model, *rig.cameras[c].model)) ++same;
      if (same < c) {
        camera_rays.push_back(camera_rays[same]);
      } else {
        camera_rays.push_back(rays.size());
        rays.emplace_back(*rig.cameras[c].model);
      }
    }
  }

  // out = r * v, lane by lane, four lanes at a time.
  static void rotate(const float r[3][3], const float v[3][kPacket], float* const out[3]) {
    for (int c = 0; c < 3; ++c) {
      const __m128 r0 = _mm_set1_ps(r[c][0]), r1 = _mm_set1_ps(r[c][1]), r2 = _mm_set1_ps(r[c][2]);
      for (int i = 0; i < kPacket; i += 4)
        _mm_storeu_ps(out[c] + i, _mm_add_ps(_mm_mul_ps(r0, _mm_loadu_ps(v[0] + i)),
                                             _mm_add_ps(_mm_mul_ps(r1, _mm_loadu_ps(v[1] + i)),
                                                        _mm_mul_ps(r2, _mm_loadu_ps(v[2] + i)))));
    }
  }

  // What the primary rays of a camera share, which Embree leaves as it is: origin, range start,
  // mask, flags, time, id.
  static void initPacket(const Eigen::Vector3f& o, Packet* P) {
    RTCRayHit16& rh = P->rh;
    for (int i = 0; i < kPacket; ++i) {
      rh.ray.org_x[i] = o.x();
      rh.ray.org_y[i] = o.y();
      rh.ray.org_z[i] = o.z();
      rh.ray.tnear[i] = 0.0f;
      rh.ray.mask[i] = kMaskCamera;
      rh.ray.flags[i] = 0;
      rh.ray.time[i] = 0.0f;
      rh.ray.id[i] = i;
    }
  }

  // rotate() sixteen lanes at a time (the same operations lane for lane).
  VILIVO_AVX512 static void rotateAvx512(const float r[3][3], const float v[3][kPacket], float* const out[3]) {
    const __m512 v0 = _mm512_loadu_ps(v[0]), v1 = _mm512_loadu_ps(v[1]), v2 = _mm512_loadu_ps(v[2]);
    for (int c = 0; c < 3; ++c)
      _mm512_storeu_ps(out[c], dot3(_mm512_set1_ps(r[c][0]), _mm512_set1_ps(r[c][1]), _mm512_set1_ps(r[c][2]), v0, v1, v2));
  }

  // The primary rays of the block at (bx, by), their differentials; returns how many are live.
  // The packet holds initPacket()'s fields for this camera.
  static int generate(const CameraRays& rays, const Eigen::Matrix3f& R, int bx, int by, bool avx512, Packet* P) {
    if (bx >= rays.width() || by >= rays.height()) return 0;  // a tile's part beyond the image
    const CameraRays::Block& B = rays.block(bx / 4, by / 4);
    // The blocks of a row lie one after the other; the table is far larger than the caches, so
    // fetch two packets ahead (the hardware prefetcher does not keep up beside the texels).
    const char* ahead = reinterpret_cast<const char*>(&B + 2);
    if (bx + 8 < rays.width())
      for (size_t line = 0; line < sizeof(CameraRays::Block); line += 64) _mm_prefetch(ahead + line, _MM_HINT_T0);
    RTCRayHit16& rh = P->rh;
    float* dir[3] = {rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
    int active = 0;
    const __m128i x = _mm_add_epi32(_mm_set1_epi32(bx), _mm_setr_epi32(0, 1, 2, 3));
    const __m128i none = _mm_set1_epi32(static_cast<int>(RTC_INVALID_GEOMETRY_ID));
    for (int i = 0; i < kPacket; i += 4) {  // a row of the block
      _mm_storeu_si128(reinterpret_cast<__m128i*>(P->x + i), x);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(P->y + i), _mm_set1_epi32(by + i / 4));
      const __m128 valid = mask4(B.valid + i);
      _mm_store_si128(reinterpret_cast<__m128i*>(P->valid + i), _mm_castps_si128(valid));
      active += laneCount(valid);
      _mm_store_ps(rh.ray.tfar + i, select(valid, _mm_set1_ps(kInf), _mm_set1_ps(-kInf)));  // inactive lanes
      _mm_store_si128(reinterpret_cast<__m128i*>(rh.hit.geomID + i), none);
      _mm_store_si128(reinterpret_cast<__m128i*>(rh.hit.instID[0] + i), none);
    }
    // Camera to world; invalid lanes hold zero bearings.
    float r[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r[a][b] = R(a, b);
    float* ddx[3] = {P->ddx[0], P->ddx[1], P->ddx[2]};
    float* ddy[3] = {P->ddy[0], P->ddy[1], P->ddy[2]};
    if (avx512) {
      rotateAvx512(r, B.bearing, dir);
      rotateAvx512(r, B.d_dx, ddx);
      rotateAvx512(r, B.d_dy, ddy);
    } else {
      rotate(r, B.bearing, dir);
      rotate(r, B.d_dx, ddx);
      rotate(r, B.d_dy, ddy);
    }
    return active;
  }

  // The surface at each hit: label, normals facing the camera, the material's albedo and the
  // texture lookups that will filter it (by the footprint: the neighbouring pixels' rays meet the
  // hit's tangent plane at p + dp, and their texture coordinates differ by duv_dp * dp),
  // emission; the sky where the ray escapes.
  void surface(Packet* P) const {
    bool has_normals[kPacket];
    int sampler[kPacket];  // a textured lane's samplerKey(), else -1
    alignas(16) float uv[2][kPacket], duv_dp[6][kPacket];
    if (avx512) {
      gatherHitsAvx512(P, has_normals, sampler, uv, duv_dp);
    } else {
      gatherHits(P, has_normals, sampler, uv, duv_dp);
    }
    alignas(64) float duv[4][kPacket];  // du/dx, dv/dx, du/dy, dv/dy
    if (avx512) {
      surfaceLanesAvx512(has_normals, duv_dp, P, duv);
    } else {
      surfaceLanes(has_normals, duv_dp, P, duv);
    }
    // The texture batches, lanes of one texture and wrap mode in lane order, in the order of
    // their first lanes: usually one for the whole packet, whose lanes are then the arrays'.
    P->n_batches = 0;
    uint32_t pending = 0;
    for (int i = 0; i < kPacket; ++i) pending |= static_cast<uint32_t>(sampler[i] >= 0) << i;
    while (pending) {
      const int first = __builtin_ctz(pending);
      const int key = sampler[first];
      Packet::TextureBatch& b = P->batches[P->n_batches++];
      int n = 0;
      for (int i = first; i < kPacket; ++i)
        if (sampler[i] == key) {
          b.lane[n++] = i;
          pending &= ~(1u << i);
        }
      b.texture = samplerTexture(key);
      b.lanes = n;
      const float* in[6] = {uv[0], uv[1], duv[0], duv[1], duv[2], duv[3]};
      alignas(64) float gathered[6][kPacket];
      if (b.lane[n - 1] != n - 1) {  // not lanes 0 .. n - 1
        for (int c = 0; c < 6; ++c) {
          for (int k = 0; k < n; ++k) gathered[c][k] = in[c][b.lane[k]];
          in[c] = gathered[c];
        }
      }
      textures[b.texture].footprint16(n, in, samplerWrapS(key), samplerWrapT(key), avx512, &b.footprint);
    }
  }

  // surface()'s gather of the hits' mesh data: label, lit, the interpolated normal (where the
  // mesh has normals), the geometric normal, albedo and emission, and for textured lanes the
  // sampler key, the interpolated texture coordinates and d(u, v)/dp; what a miss leaves
  // elsewhere.
  void gatherHits(Packet* P, bool has_normals[kPacket], int sampler[kPacket], float uv[2][kPacket],
                  float duv_dp[6][kPacket]) const {
    const RTCRayHit16& rh = P->rh;
  // What a miss leaves, whole arrays at a time; then the hits, gathered lane by lane.
  std::fill_n(P->lit, kPacket, false);
  std::fill_n(P->label, kPacket, static_cast<uint8_t>(SemanticClass::kSky));
  std::fill_n(has_normals, kPacket, false);
  std::fill_n(sampler, kPacket, -1);
  for (int c = 0; c < 3; ++c)
    for (float* a : {P->n[c], P->ng[c], P->albedo[c], P->radiance[c]}) std::fill_n(a, kPacket, 0.0f);
  for (int c = 0; c < 6; ++c) std::fill_n(duv_dp[c], kPacket, 0.0f);
  std::fill_n(uv[0], kPacket, 0.0f);
  std::fill_n(uv[1], kPacket, 0.0f);
  // Neighbouring lanes mostly hit one triangle: its mesh, material and vertices are looked up
  // again only where the triangle changes.
  unsigned last_geom = RTC_INVALID_GEOMETRY_ID, last_prim = 0;
  const Mesh* mesh = nullptr;
  const Material* mat = nullptr;
  const Eigen::Vector3f* ng = nullptr;
  const Eigen::Vector3f* normal[3] = {nullptr, nullptr, nullptr};
  const Eigen::Vector2f* tex_uv[3] = {nullptr, nullptr, nullptr};
  const Eigen::Matrix<float, 2, 3>* M = nullptr;
  bool textured = false;
  for (int i = 0; i < kPacket; ++i) {
    const unsigned geom = rh.hit.geomID[i];
    if (!P->valid[i] || geom == RTC_INVALID_GEOMETRY_ID) continue;
    const unsigned prim = rh.hit.primID[i];
    if (geom != last_geom) {
      mesh = &scene.meshes[geom];
      mat = mesh->material >= 0 ? &scene.materials[mesh->material] : nullptr;
      textured = mat && mat->base_colour_texture >= 0 && !mesh->uvs.empty();
    }
    P->label[i] = static_cast<uint8_t>(mesh->semantic_class);
    if (mesh->semantic_class == SemanticClass::kSky) {  // no shading, no shadows
      last_geom = geom;
      last_prim = ~0u;  // no triangle looked up
      continue;
    }
    if (geom != last_geom || prim != last_prim) {
      ng = &bvh.geometricNormal(geom, prim);
      const uint32_t* v = &mesh->indices[3 * prim];
      for (int k = 0; k < 3; ++k) {
        if (!mesh->normals.empty()) normal[k] = &mesh->normals[v[k]];
        if (textured) tex_uv[k] = &mesh->uvs[v[k]];
      }
      if (textured) M = &bvh.dUvDp(geom, prim);
      last_geom = geom;
      last_prim = prim;
    }
    P->lit[i] = true;
    const float bu = rh.hit.u[i], bv = rh.hit.v[i], bw = 1.0f - bu - bv;
    if (!mesh->normals.empty()) {
      has_normals[i] = true;
      const Eigen::Vector3f n = bw * *normal[0] + bu * *normal[1] + bv * *normal[2];
      for (int c = 0; c < 3; ++c) P->n[c][i] = n[c];
    }
    for (int c = 0; c < 3; ++c) P->ng[c][i] = (*ng)[c];
    const Eigen::Vector3f albedo = mat ? mat->base_colour : Eigen::Vector3f::Ones();
    for (int c = 0; c < 3; ++c) {
      P->albedo[c][i] = albedo[c];
      P->radiance[c][i] = mat ? mat->emissive[c] : 0.0f;
    }
    if (textured) {
      sampler[i] = samplerKey(*mat);
      const Eigen::Vector2f t = bw * *tex_uv[0] + bu * *tex_uv[1] + bv * *tex_uv[2];
      uv[0][i] = t.x();
      uv[1][i] = t.y();
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 3; ++c) duv_dp[3 * r + c][i] = (*M)(r, c);
    }
  }
  }

  // gatherHits() sixteen lanes at a time: each triangle the packet hits is looked up once and
  // its data broadcast to its lanes (the same operations lane for lane).
  VILIVO_AVX512 void gatherHitsAvx512(Packet* P, bool has_normals[kPacket], int sampler[kPacket],
                                      float uv[2][kPacket], float duv_dp[6][kPacket]) const {
    const RTCRayHit16& rh = P->rh;
    const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
    const __m512i geom = _mm512_loadu_si512(rh.hit.geomID), prim = _mm512_loadu_si512(rh.hit.primID);
    const __m512i valid = _mm512_loadu_si512(P->valid);
    __mmask16 left = _mm512_test_epi32_mask(valid, valid) &
                     _mm512_cmpneq_epi32_mask(geom, _mm512_set1_epi32(static_cast<int>(RTC_INVALID_GEOMETRY_ID)));
    const __m512 bu = _mm512_loadu_ps(rh.hit.u), bv = _mm512_loadu_ps(rh.hit.v);
    const __m512 bw = _mm512_sub_ps(_mm512_sub_ps(one, bu), bv);
    __m512 n[3] = {zero, zero, zero}, ng[3] = {zero, zero, zero}, albedo[3] = {zero, zero, zero};
    __m512 radiance[3] = {zero, zero, zero}, t_uv[2] = {zero, zero}, M[6] = {zero, zero, zero, zero, zero, zero};
    __m512i label = _mm512_set1_epi32(static_cast<int>(SemanticClass::kSky)), key = _mm512_set1_epi32(-1);
    __mmask16 lit = 0, normals = 0;
    while (left) {
      const unsigned g = rh.hit.geomID[__builtin_ctz(left)];
      const __mmask16 in_mesh = left & _mm512_cmpeq_epi32_mask(geom, _mm512_set1_epi32(static_cast<int>(g)));
      left &= static_cast<__mmask16>(~in_mesh);
      const Mesh& mesh = scene.meshes[g];
      label = _mm512_mask_mov_epi32(label, in_mesh, _mm512_set1_epi32(static_cast<int>(mesh.semantic_class)));
      if (mesh.semantic_class == SemanticClass::kSky) continue;  // no shading, no shadows
      lit |= in_mesh;
      const Material* mat = mesh.material >= 0 ? &scene.materials[mesh.material] : nullptr;
      const bool textured = mat && mat->base_colour_texture >= 0 && !mesh.uvs.empty();
      const Eigen::Vector3f a = mat ? mat->base_colour : Eigen::Vector3f::Ones();
      for (int c = 0; c < 3; ++c) {
        albedo[c] = _mm512_mask_mov_ps(albedo[c], in_mesh, _mm512_set1_ps(a[c]));
        radiance[c] = _mm512_mask_mov_ps(radiance[c], in_mesh, _mm512_set1_ps(mat ? mat->emissive[c] : 0.0f));
      }
      if (!mesh.normals.empty()) normals |= in_mesh;
      if (textured)
        key = _mm512_mask_mov_epi32(key, in_mesh, _mm512_set1_epi32(samplerKey(*mat)));
      for (__mmask16 tri_left = in_mesh; tri_left;) {
        const unsigned t = rh.hit.primID[__builtin_ctz(tri_left)];
        const __mmask16 tri = tri_left & _mm512_cmpeq_epi32_mask(prim, _mm512_set1_epi32(static_cast<int>(t)));
        tri_left &= static_cast<__mmask16>(~tri);
        const Eigen::Vector3f& g_n = bvh.geometricNormal(g, t);
        for (int c = 0; c < 3; ++c) ng[c] = _mm512_mask_mov_ps(ng[c], tri, _mm512_set1_ps(g_n[c]));
        const uint32_t* v = &mesh.indices[3 * t];
        if (!mesh.normals.empty()) {
          const Eigen::Vector3f &n0 = mesh.normals[v[0]], &n1 = mesh.normals[v[1]], &n2 = mesh.normals[v[2]];
          for (int c = 0; c < 3; ++c)
            n[c] = _mm512_mask_mov_ps(n[c], tri,
                                      _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(bw, _mm512_set1_ps(n0[c])),
                                                                  _mm512_mul_ps(bu, _mm512_set1_ps(n1[c]))),
                                                    _mm512_mul_ps(bv, _mm512_set1_ps(n2[c]))));
        }
        if (textured) {
          const Eigen::Vector2f &t0 = mesh.uvs[v[0]], &t1 = mesh.uvs[v[1]], &t2 = mesh.uvs[v[2]];
          for (int c = 0; c < 2; ++c)
            t_uv[c] = _mm512_mask_mov_ps(t_uv[c], tri,
                                         _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(bw, _mm512_set1_ps(t0[c])),
                                                                     _mm512_mul_ps(bu, _mm512_set1_ps(t1[c]))),
                                                       _mm512_mul_ps(bv, _mm512_set1_ps(t2[c]))));
          const Eigen::Matrix<float, 2, 3>& d = bvh.dUvDp(g, t);
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 3; ++c) M[3 * r + c] = _mm512_mask_mov_ps(M[3 * r + c], tri, _mm512_set1_ps(d(r, c)));
        }
      }
    }
    const __m128i one_byte = _mm_set1_epi8(1);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(P->lit), _mm_maskz_mov_epi8(lit, one_byte));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(has_normals), _mm_maskz_mov_epi8(normals, one_byte));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(P->label), _mm512_maskz_cvtepi32_epi8(0xFFFF, label));  // GCC bug 105593 again
    _mm512_storeu_si512(sampler, key);
    for (int c = 0; c < 3; ++c) {
      _mm512_storeu_ps(P->n[c], n[c]);
      _mm512_storeu_ps(P->ng[c], ng[c]);
      _mm512_storeu_ps(P->albedo[c], albedo[c]);
      _mm512_storeu_ps(P->radiance[c], radiance[c]);
    }
    for (int c = 0; c < 2; ++c) _mm512_storeu_ps(uv[c], t_uv[c]);
    for (int c = 0; c < 6; ++c) _mm512_storeu_ps(duv_dp[c], M[c]);
  }

  // surface()'s lane arithmetic: the sky where the ray escapes, the normals facing the camera, the
  // hit points and the footprints' texture-space axes (du/dx, dv/dx, du/dy, dv/dy).
  void surfaceLanes(const bool has_normals[kPacket], const float duv_dp[6][kPacket], Packet* P,
                    float duv[4][kPacket]) const {
    const RTCRayHit16& rh = P->rh;
    const float* d[3] = {rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
  // Four lanes at a time in SSE (the same IEEE operations as one lane at a time; a sign flip
  // is a multiplication by -1, exact).
  const __m128 zero = _mm_setzero_ps(), minus = _mm_set1_ps(-1.0f), plus = _mm_set1_ps(1.0f);
  const auto load = [](const float* p) { return _mm_load_ps(p); };
  for (int i = 0; i < kPacket; i += 4) {
    const __m128 dx = load(d[0] + i), dy = load(d[1] + i), dz = load(d[2] + i);
    const __m128 lit = mask4(P->lit + i);
    // The sky, for lanes that see it.
    const __m128 s = _mm_sqrt_ps(_mm_max_ps(dz, zero));
    const __m128 below_horizon = _mm_cmplt_ps(dz, zero);
    for (int c = 0; c < 3; ++c) {
      const __m128 h = _mm_set1_ps(scene.sky_horizon[c]), z = _mm_set1_ps(scene.sky_zenith[c]);
      const __m128 sky = select(below_horizon, _mm_mul_ps(_mm_set1_ps(0.6f), h),
                                _mm_add_ps(h, _mm_mul_ps(s, _mm_sub_ps(z, h))));
      _mm_store_ps(P->radiance[c] + i, select(lit, load(P->radiance[c] + i), sky));
    }
    __m128 gx = load(P->ng[0] + i), gy = load(P->ng[1] + i), gz = load(P->ng[2] + i);
    const __m128 g_sign = select(_mm_cmpgt_ps(dot3(gx, gy, gz, dx, dy, dz), zero), minus, plus);
    gx = _mm_mul_ps(g_sign, gx);
    gy = _mm_mul_ps(g_sign, gy);
    gz = _mm_mul_ps(g_sign, gz);
    const __m128 mx = load(P->n[0] + i), my = load(P->n[1] + i), mz = load(P->n[2] + i);
    const __m128 len = _mm_sqrt_ps(dot3(mx, my, mz, mx, my, mz));
    const __m128 normalised = _mm_and_ps(mask4(has_normals + i), _mm_cmpgt_ps(len, zero));
    __m128 nx = select(normalised, _mm_div_ps(mx, len), gx);
    __m128 ny = select(normalised, _mm_div_ps(my, len), gy);
    __m128 nz = select(normalised, _mm_div_ps(mz, len), gz);
    const __m128 n_sign = select(_mm_cmplt_ps(dot3(nx, ny, nz, gx, gy, gz), zero), minus, plus);
    nx = _mm_mul_ps(n_sign, nx);
    ny = _mm_mul_ps(n_sign, ny);
    nz = _mm_mul_ps(n_sign, nz);
    _mm_store_ps(P->n[0] + i, nx);
    _mm_store_ps(P->n[1] + i, ny);
    _mm_store_ps(P->n[2] + i, nz);
    _mm_store_ps(P->ng[0] + i, gx);
    _mm_store_ps(P->ng[1] + i, gy);
    _mm_store_ps(P->ng[2] + i, gz);
    const __m128 t = load(rh.ray.tfar + i);
    _mm_store_ps(P->p[0] + i, _mm_add_ps(load(rh.ray.org_x + i), _mm_mul_ps(t, dx)));
    _mm_store_ps(P->p[1] + i, _mm_add_ps(load(rh.ray.org_y + i), _mm_mul_ps(t, dy)));
    _mm_store_ps(P->p[2] + i, _mm_add_ps(load(rh.ray.org_z + i), _mm_mul_ps(t, dz)));
    // The footprint's texture-space axes.
    const __m128 dn = dot3(dx, dy, dz, gx, gy, gz);
    const __m128 grazing = _mm_cmpngt_ps(_mm_andnot_ps(_mm_set1_ps(-0.0f), dn), _mm_set1_ps(1e-6f));
    const __m128 ax = load(P->ddx[0] + i), ay = load(P->ddx[1] + i), az = load(P->ddx[2] + i);
    const __m128 bx = load(P->ddy[0] + i), by = load(P->ddy[1] + i), bz = load(P->ddy[2] + i);
    const __m128 kx = _mm_div_ps(dot3(ax, ay, az, gx, gy, gz), dn);
    const __m128 ky = _mm_div_ps(dot3(bx, by, bz, gx, gy, gz), dn);
    const __m128 px = _mm_mul_ps(t, _mm_sub_ps(ax, _mm_mul_ps(kx, dx)));
    const __m128 py = _mm_mul_ps(t, _mm_sub_ps(ay, _mm_mul_ps(kx, dy)));
    const __m128 pz = _mm_mul_ps(t, _mm_sub_ps(az, _mm_mul_ps(kx, dz)));
    const __m128 qx = _mm_mul_ps(t, _mm_sub_ps(bx, _mm_mul_ps(ky, dx)));
    const __m128 qy = _mm_mul_ps(t, _mm_sub_ps(by, _mm_mul_ps(ky, dy)));
    const __m128 qz = _mm_mul_ps(t, _mm_sub_ps(bz, _mm_mul_ps(ky, dz)));
    const __m128 inf = _mm_set1_ps(kInf);
    const __m128 m0 = load(duv_dp[0] + i), m1 = load(duv_dp[1] + i), m2 = load(duv_dp[2] + i);
    const __m128 m3 = load(duv_dp[3] + i), m4 = load(duv_dp[4] + i), m5 = load(duv_dp[5] + i);
    _mm_store_ps(duv[0] + i, select(grazing, inf, dot3(m0, m1, m2, px, py, pz)));
    _mm_store_ps(duv[1] + i, select(grazing, inf, dot3(m3, m4, m5, px, py, pz)));
    _mm_store_ps(duv[2] + i, select(grazing, inf, dot3(m0, m1, m2, qx, qy, qz)));
    _mm_store_ps(duv[3] + i, select(grazing, inf, dot3(m3, m4, m5, qx, qy, qz)));
  }
  }

  // surfaceLanes() sixteen lanes at a time (the same operations lane for lane).
  VILIVO_AVX512 void surfaceLanesAvx512(const bool has_normals[kPacket], const float duv_dp[6][kPacket],
                                        Packet* P, float duv[4][kPacket]) const {
    const RTCRayHit16& rh = P->rh;
    const __m512 zero = _mm512_setzero_ps(), minus = _mm512_set1_ps(-1.0f), plus = _mm512_set1_ps(1.0f);
    const __m512 dx = _mm512_loadu_ps(rh.ray.dir_x), dy = _mm512_loadu_ps(rh.ray.dir_y), dz = _mm512_loadu_ps(rh.ray.dir_z);
    const __mmask16 lit = mask16(P->lit);
    // The sky, for lanes that see it.
    const __m512 s = sqrt16(_mm512_mask_blend_ps(_mm512_cmp_ps_mask(dz, zero, _CMP_GT_OQ), zero, dz));  // max(dz, 0)
    const __mmask16 below_horizon = _mm512_cmp_ps_mask(dz, zero, _CMP_LT_OS);
    for (int c = 0; c < 3; ++c) {
      const __m512 h = _mm512_set1_ps(scene.sky_horizon[c]), z = _mm512_set1_ps(scene.sky_zenith[c]);
      const __m512 sky = select(below_horizon, _mm512_mul_ps(_mm512_set1_ps(0.6f), h),
                                _mm512_add_ps(h, _mm512_mul_ps(s, _mm512_sub_ps(z, h))));
      _mm512_storeu_ps(P->radiance[c], select(lit, _mm512_loadu_ps(P->radiance[c]), sky));
    }
    __m512 gx = _mm512_loadu_ps(P->ng[0]), gy = _mm512_loadu_ps(P->ng[1]), gz = _mm512_loadu_ps(P->ng[2]);
    const __m512 g_sign = select(_mm512_cmp_ps_mask(dot3(gx, gy, gz, dx, dy, dz), zero, _CMP_GT_OS), minus, plus);
    gx = _mm512_mul_ps(g_sign, gx);
    gy = _mm512_mul_ps(g_sign, gy);
    gz = _mm512_mul_ps(g_sign, gz);
    const __m512 mx = _mm512_loadu_ps(P->n[0]), my = _mm512_loadu_ps(P->n[1]), mz = _mm512_loadu_ps(P->n[2]);
    const __m512 len = sqrt16(dot3(mx, my, mz, mx, my, mz));
    const __mmask16 normalised = mask16(has_normals) & _mm512_cmp_ps_mask(len, zero, _CMP_GT_OS);
    __m512 nx = select(normalised, _mm512_div_ps(mx, len), gx);
    __m512 ny = select(normalised, _mm512_div_ps(my, len), gy);
    __m512 nz = select(normalised, _mm512_div_ps(mz, len), gz);
    const __m512 n_sign = select(_mm512_cmp_ps_mask(dot3(nx, ny, nz, gx, gy, gz), zero, _CMP_LT_OS), minus, plus);
    nx = _mm512_mul_ps(n_sign, nx);
    ny = _mm512_mul_ps(n_sign, ny);
    nz = _mm512_mul_ps(n_sign, nz);
    _mm512_storeu_ps(P->n[0], nx);
    _mm512_storeu_ps(P->n[1], ny);
    _mm512_storeu_ps(P->n[2], nz);
    _mm512_storeu_ps(P->ng[0], gx);
    _mm512_storeu_ps(P->ng[1], gy);
    _mm512_storeu_ps(P->ng[2], gz);
    const __m512 t = _mm512_loadu_ps(rh.ray.tfar);
    _mm512_storeu_ps(P->p[0], _mm512_add_ps(_mm512_loadu_ps(rh.ray.org_x), _mm512_mul_ps(t, dx)));
    _mm512_storeu_ps(P->p[1], _mm512_add_ps(_mm512_loadu_ps(rh.ray.org_y), _mm512_mul_ps(t, dy)));
    _mm512_storeu_ps(P->p[2], _mm512_add_ps(_mm512_loadu_ps(rh.ray.org_z), _mm512_mul_ps(t, dz)));
    // The footprint's texture-space axes.
    const __m512 dn = dot3(dx, dy, dz, gx, gy, gz);
    const __m512 abs_dn = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(dn), _mm512_set1_epi32(0x7fffffff)));
    const __mmask16 grazing = _mm512_cmp_ps_mask(abs_dn, _mm512_set1_ps(1e-6f), _CMP_NGT_US);
    const __m512 ax = _mm512_loadu_ps(P->ddx[0]), ay = _mm512_loadu_ps(P->ddx[1]), az = _mm512_loadu_ps(P->ddx[2]);
    const __m512 bx = _mm512_loadu_ps(P->ddy[0]), by = _mm512_loadu_ps(P->ddy[1]), bz = _mm512_loadu_ps(P->ddy[2]);
    const __m512 kx = _mm512_div_ps(dot3(ax, ay, az, gx, gy, gz), dn);
    const __m512 ky = _mm512_div_ps(dot3(bx, by, bz, gx, gy, gz), dn);
    const __m512 px = _mm512_mul_ps(t, _mm512_sub_ps(ax, _mm512_mul_ps(kx, dx)));
    const __m512 py = _mm512_mul_ps(t, _mm512_sub_ps(ay, _mm512_mul_ps(kx, dy)));
    const __m512 pz = _mm512_mul_ps(t, _mm512_sub_ps(az, _mm512_mul_ps(kx, dz)));
    const __m512 qx = _mm512_mul_ps(t, _mm512_sub_ps(bx, _mm512_mul_ps(ky, dx)));
    const __m512 qy = _mm512_mul_ps(t, _mm512_sub_ps(by, _mm512_mul_ps(ky, dy)));
    const __m512 qz = _mm512_mul_ps(t, _mm512_sub_ps(bz, _mm512_mul_ps(ky, dz)));
    const __m512 inf = _mm512_set1_ps(kInf);
    const __m512 m0 = _mm512_loadu_ps(duv_dp[0]), m1 = _mm512_loadu_ps(duv_dp[1]), m2 = _mm512_loadu_ps(duv_dp[2]);
    const __m512 m3 = _mm512_loadu_ps(duv_dp[3]), m4 = _mm512_loadu_ps(duv_dp[4]), m5 = _mm512_loadu_ps(duv_dp[5]);
    _mm512_storeu_ps(duv[0], select(grazing, inf, dot3(m0, m1, m2, px, py, pz)));
    _mm512_storeu_ps(duv[1], select(grazing, inf, dot3(m3, m4, m5, px, py, pz)));
    _mm512_storeu_ps(duv[2], select(grazing, inf, dot3(m0, m1, m2, qx, qy, qz)));
    _mm512_storeu_ps(duv[3], select(grazing, inf, dot3(m3, m4, m5, qx, qy, qz)));
  }

  // The albedo of textured lanes times their filtered texels (surface() addressed them).
  void albedo(Packet* P) const {
    for (int j = 0; j < P->n_batches; ++j) {
      const Packet::TextureBatch& b = P->batches[j];
      alignas(64) float texel[3][kPacket];
      textures[b.texture].resolve16(b.footprint, texel);
      for (int k = 0; k < b.lanes; ++k)
        for (int c = 0; c < 3; ++c) P->albedo[c][b.lane[k]] *= texel[c][k];
    }
  }

  // The light at each lit point: ambient, sky and the unshadowed lamps summed in `irradiance`,
  // the sun and the strongest `shadowed_lamps` lamps as lights for shadow rays.
  void light(int shadowed_lamps, Packet* P) const {
    if (avx512) {
      skyAndSunsAvx512(P);
    } else {
      skyAndSuns(P);
    }
    if (scene.lamps.empty()) return;
    lampLights(shadowed_lamps, P);
  }

  // light()'s sky, ambient and suns, four lanes at a time.
  void skyAndSuns(Packet* P) const {
    for (int i = 0; i < kPacket; ++i) {
      // The sky hemisphere, by how much the surface faces up, and the ambient term.
      const float up = 0.5f * (1.0f + P->n[2][i]);
      for (int c = 0; c < 3; ++c)
        P->irradiance[c][i] = scene.ambient[c] + kPi * (up * scene.sky_zenith[c] +
                                                          (1.0f - up) * 0.5f * scene.sky_horizon[c]);
      P->lights[i] = 0;
      for (int c = 0; c < 3; ++c) P->light_e[0][c][i] = P->light_dir[0][c][i] = 0.0f;
      P->light_dist[0][i] = 0.0f;
    }
    // The first sun that a lit point faces, four lanes at a time.
    for (const DirectionalLight& sun : scene.suns) {
      const __m128 l[3] = {_mm_set1_ps(sun.direction_to_light.x()), _mm_set1_ps(sun.direction_to_light.y()),
                           _mm_set1_ps(sun.direction_to_light.z())};
      const __m128 zero = _mm_setzero_ps();
      const auto load = [](const float* p) { return _mm_load_ps(p); };
      for (int i = 0; i < kPacket; i += 4) {
        const __m128 c = dot3(load(P->n[0] + i), load(P->n[1] + i), load(P->n[2] + i), l[0], l[1], l[2]);
        const __m128 cg = dot3(load(P->ng[0] + i), load(P->ng[1] + i), load(P->ng[2] + i), l[0], l[1], l[2]);
        const __m128i lights = _mm_loadu_si128(reinterpret_cast<const __m128i*>(P->lights + i));
        const __m128 lit = _mm_and_ps(_mm_and_ps(mask4(P->lit + i), _mm_castsi128_ps(_mm_cmpeq_epi32(lights, _mm_setzero_si128()))),
                                      _mm_and_ps(_mm_cmpgt_ps(c, zero), _mm_cmpgt_ps(cg, zero)));
        for (int k = 0; k < 3; ++k) {
          _mm_store_ps(P->light_e[0][k] + i, select(lit, _mm_mul_ps(c, _mm_set1_ps(sun.irradiance[k])), load(P->light_e[0][k] + i)));
          _mm_store_ps(P->light_dir[0][k] + i, select(lit, l[k], load(P->light_dir[0][k] + i)));
        }
        _mm_store_ps(P->light_dist[0] + i, select(lit, _mm_set1_ps(kInf), load(P->light_dist[0] + i)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(P->lights + i),
                         _mm_castps_si128(select(lit, _mm_castsi128_ps(_mm_set1_epi32(1)), _mm_castsi128_ps(lights))));
      }
    }
  }

  // skyAndSuns() sixteen lanes at a time (the same operations lane for lane, so the same bytes).
  VILIVO_AVX512 void skyAndSunsAvx512(Packet* P) const {
    const __m512 one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(0.5f), zero = _mm512_setzero_ps();
    const __m512 up = _mm512_mul_ps(half, _mm512_add_ps(one, _mm512_loadu_ps(P->n[2])));
    const __m512 down_half = _mm512_mul_ps(_mm512_sub_ps(one, up), half);
    for (int c = 0; c < 3; ++c)
      _mm512_storeu_ps(P->irradiance[c], _mm512_add_ps(_mm512_set1_ps(scene.ambient[c]),
          _mm512_mul_ps(_mm512_set1_ps(kPi), _mm512_add_ps(_mm512_mul_ps(up, _mm512_set1_ps(scene.sky_zenith[c])),
                                                           _mm512_mul_ps(down_half, _mm512_set1_ps(scene.sky_horizon[c]))))));
    __m512i lights = _mm512_setzero_si512();
    __m512 e[3] = {zero, zero, zero}, dir[3] = {zero, zero, zero}, dist = zero;
    const __mmask16 surface = mask16(P->lit);
    const __m512 n[3] = {_mm512_loadu_ps(P->n[0]), _mm512_loadu_ps(P->n[1]), _mm512_loadu_ps(P->n[2])};
    const __m512 ng[3] = {_mm512_loadu_ps(P->ng[0]), _mm512_loadu_ps(P->ng[1]), _mm512_loadu_ps(P->ng[2])};
    for (const DirectionalLight& sun : scene.suns) {
      const __m512 l[3] = {_mm512_set1_ps(sun.direction_to_light.x()), _mm512_set1_ps(sun.direction_to_light.y()),
                           _mm512_set1_ps(sun.direction_to_light.z())};
      const __m512 c = dot3(n[0], n[1], n[2], l[0], l[1], l[2]);
      const __m512 cg = dot3(ng[0], ng[1], ng[2], l[0], l[1], l[2]);
      const __mmask16 lit = surface & _mm512_cmpeq_epi32_mask(lights, _mm512_setzero_si512()) &
                            _mm512_cmp_ps_mask(c, zero, _CMP_GT_OS) & _mm512_cmp_ps_mask(cg, zero, _CMP_GT_OS);
      for (int k = 0; k < 3; ++k) {
        e[k] = _mm512_mask_mov_ps(e[k], lit, _mm512_mul_ps(c, _mm512_set1_ps(sun.irradiance[k])));
        dir[k] = _mm512_mask_mov_ps(dir[k], lit, l[k]);
      }
      dist = _mm512_mask_mov_ps(dist, lit, _mm512_set1_ps(kInf));
      lights = _mm512_mask_mov_epi32(lights, lit, _mm512_set1_epi32(1));
    }
    for (int k = 0; k < 3; ++k) {
      _mm512_storeu_ps(P->light_e[0][k], e[k]);
      _mm512_storeu_ps(P->light_dir[0][k], dir[k]);
    }
    _mm512_storeu_ps(P->light_dist[0], dist);
    _mm512_storeu_si512(P->lights, lights);
  }

  // light()'s lamps: the strongest `shadowed_lamps` as lights for shadow rays, the others summed.
  void lampLights(int shadowed_lamps, Packet* P) const {
    for (int i = 0; i < kPacket; ++i) {
      if (!P->lit[i]) continue;
      const Eigen::Vector3f n(P->n[0][i], P->n[1][i], P->n[2][i]);
      const Eigen::Vector3f ng(P->ng[0][i], P->ng[1][i], P->ng[2][i]);
      const Eigen::Vector3f p(P->p[0][i], P->p[1][i], P->p[2][i]);
      Eigen::Vector3f total = Eigen::Vector3f::Zero();
      LampGrid::Strongest strongest;
      lamps.light(p, n, ng, shadowed_lamps, &total, &strongest);
      for (int k = 0; k < strongest.count; ++k) {
        const int slot = P->lights[i]++;
        for (int c = 0; c < 3; ++c) {
          P->light_e[slot][c][i] = strongest.irradiance[k][c];
          P->light_dir[slot][c][i] = strongest.direction[k][c];
        }
        P->light_dist[slot][i] = strongest.distance[k];
        total -= strongest.irradiance[k];
      }
      // Rounding can leave -1e-9 where every lamp was kept.
      for (int c = 0; c < 3; ++c) P->irradiance[c][i] += std::max(total[c], 0.0f);
    }
  }

  // shadows()' ray origins sixteen lanes at a time (the same operations lane for lane; max(a, b)
  // as SSE's maxps takes it: a where a > b, else b).
  VILIVO_AVX512 static void shadowOriginsAvx512(const Packet& P, float* const origin[3]) {
    const __m512 t = _mm512_mul_ps(_mm512_loadu_ps(P.rh.ray.tfar), _mm512_set1_ps(1e-3f)), one = _mm512_set1_ps(1.0f);
    const __m512 scale = _mm512_mask_blend_ps(_mm512_cmp_ps_mask(t, one, _CMP_GT_OQ), one, t);
    const __m512 offset = _mm512_mul_ps(_mm512_set1_ps(2e-3f), scale);
    for (int c = 0; c < 3; ++c)
      _mm512_storeu_ps(origin[c], _mm512_add_ps(_mm512_loadu_ps(P.p[c]), _mm512_mul_ps(offset, _mm512_loadu_ps(P.ng[c]))));
  }

  // shadows()' rays towards light slot k sixteen lanes at a time; returns how many are live.
  VILIVO_AVX512 static int shadowRaysAvx512(const Packet& P, int k, int svalid[kPacket], RTCRay16* sr) {
    const __mmask16 on = mask16(P.lit) & _mm512_cmpgt_epi32_mask(_mm512_loadu_si512(P.lights), _mm512_set1_epi32(k));
    _mm512_storeu_si512(svalid, _mm512_maskz_mov_epi32(on, _mm512_set1_epi32(-1)));
    const __m512 d = _mm512_loadu_ps(P.light_dist[k]), inf = _mm512_set1_ps(kInf);
    const __m512 abs_d = _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(d), _mm512_set1_epi32(0x7fffffff)));
    const __mmask16 unbounded = _mm512_cmp_ps_mask(abs_d, inf, _CMP_EQ_OQ);  // std::isinf
    _mm512_storeu_ps(sr->tfar, select(on, select(unbounded, inf, _mm512_sub_ps(d, _mm512_set1_ps(1e-3f))), _mm512_set1_ps(-kInf)));
    _mm512_storeu_ps(sr->dir_x, _mm512_loadu_ps(P.light_dir[k][0]));
    _mm512_storeu_ps(sr->dir_y, _mm512_loadu_ps(P.light_dir[k][1]));
    _mm512_storeu_ps(sr->dir_z, _mm512_loadu_ps(P.light_dir[k][2]));
    int live = 0;
    for (unsigned m = on; m; m &= m - 1) ++live;
    return live;
  }

  // One packet of shadow rays per light slot; returns how many rays were traced.
  uint64_t shadows(bool avx512, Packet* P) const {
    int max_lights = 0;
    for (int i = 0; i < kPacket; ++i) max_lights = std::max(max_lights, P->lit[i] ? P->lights[i] : 0);
    uint64_t traced = 0;
    RTCIntersectContext ctx;
    // The fields a light does not change, once; Embree writes only tfar.
    alignas(64) RTCRay16 sr;
    for (int i = 0; i < kPacket; ++i) {
      sr.tnear[i] = 0.0f;
      sr.mask[i] = kMaskShadow;
      sr.flags[i] = 0;
      sr.time[i] = 0.0f;
      sr.id[i] = i;
    }
    // Off the surface by a margin that grows with the distance (float precision of the hit).
    float* origin[3] = {sr.org_x, sr.org_y, sr.org_z};
    if (avx512) shadowOriginsAvx512(*P, origin);
    else for (int i = 0; i < kPacket; i += 4) {
      // max(t / 1000, 1) as std::max(1, t / 1000) takes it, 1 where t is undefined
      const __m128 scale = _mm_max_ps(_mm_mul_ps(_mm_load_ps(P->rh.ray.tfar + i), _mm_set1_ps(1e-3f)), _mm_set1_ps(1.0f));
      const __m128 offset = _mm_mul_ps(_mm_set1_ps(2e-3f), scale);
      for (int c = 0; c < 3; ++c)
        _mm_store_ps(origin[c] + i, _mm_add_ps(_mm_load_ps(P->p[c] + i), _mm_mul_ps(offset, _mm_load_ps(P->ng[c] + i))));
    }
    float* dir[3] = {sr.dir_x, sr.dir_y, sr.dir_z};
    for (int k = 0; k < max_lights; ++k) {
      // Lanes with a k-th light; up to it, less a millimetre, or unbounded towards a sun.
      alignas(64) int svalid[kPacket];
      int any = 0;
      std::fill(P->visible[k], P->visible[k] + kPacket, false);
      if (avx512) any = shadowRaysAvx512(*P, k, svalid, &sr);
      else for (int i = 0; i < kPacket; i += 4) {
        const __m128i lights = _mm_loadu_si128(reinterpret_cast<const __m128i*>(P->lights + i));
        const __m128 on = _mm_and_ps(mask4(P->lit + i), _mm_castsi128_ps(_mm_cmpgt_epi32(lights, _mm_set1_epi32(k))));
        _mm_store_si128(reinterpret_cast<__m128i*>(svalid + i), _mm_castps_si128(on));
        any += laneCount(on);
        const __m128 d = _mm_load_ps(P->light_dist[k] + i), inf = _mm_set1_ps(kInf);
        const __m128 unbounded = _mm_cmpeq_ps(_mm_andnot_ps(_mm_set1_ps(-0.0f), d), inf);  // std::isinf
        _mm_store_ps(sr.tfar + i, select(on, select(unbounded, inf, _mm_sub_ps(d, _mm_set1_ps(1e-3f))), _mm_set1_ps(-kInf)));
        for (int c = 0; c < 3; ++c) _mm_store_ps(dir[c] + i, _mm_load_ps(P->light_dir[k][c] + i));  // unread where off
      }
      if (!any) continue;
      traced += any;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // one light, a 4 x 4 block of points
      rtcOccluded16(svalid, bvh.handle(), &ctx, &sr);
      for (int i = 0; i < kPacket; ++i)
        if (svalid[i]) P->visible[k][i] = sr.tfar[i] >= 0.0f;
    }
    return traced;
  }

  // integrate()'s lit case sixteen lanes at a time (the same operations lane for lane).
  VILIVO_AVX512 static void integrateAvx512(const Packet& P, int max_lights, float L[3][kPacket]) {
    const __mmask16 lit = mask16(P.lit);
    const __m512i lights = _mm512_loadu_si512(P.lights);
    __mmask16 on[Packet::kMaxLights];
    for (int k = 0; k < max_lights; ++k) {
      on[k] = _mm512_cmpgt_epi32_mask(lights, _mm512_set1_epi32(k)) & mask16(P.visible[k]);
    }
    for (int c = 0; c < 3; ++c) {
      __m512 E = _mm512_loadu_ps(P.irradiance[c]);
      for (int k = 0; k < max_lights; ++k) E = _mm512_add_ps(E, _mm512_maskz_mov_ps(on[k], _mm512_loadu_ps(P.light_e[k][c])));
      const __m512 reflected = _mm512_mul_ps(_mm512_set1_ps(kInvPi), _mm512_mul_ps(_mm512_loadu_ps(P.albedo[c]), E));
      _mm512_storeu_ps(L[c], _mm512_add_ps(_mm512_loadu_ps(P.radiance[c]), _mm512_maskz_mov_ps(lit, reflected)));
    }
  }

  // Radiance towards the camera: emission (or the sky) plus Lambertian reflection of the light.
  static void integrate(const Packet& P, bool lighting, bool avx512, float L[3][kPacket]) {
    if (!lighting) {
      for (int c = 0; c < 3; ++c)
        for (int i = 0; i < kPacket; ++i) L[c][i] = P.radiance[c][i] + (P.lit[i] ? P.albedo[c][i] : 0.0f);
      return;
    }
    // Four lanes at a time: a light a lane lacks or that is shadowed adds +0, which leaves E
    // (never -0) as it is.
    int max_lights = 0;
    for (int i = 0; i < kPacket; ++i) max_lights = std::max(max_lights, P.lights[i]);
    if (avx512) {
      integrateAvx512(P, max_lights, L);
      return;
    }
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < kPacket; i += 4) {
        __m128 E = _mm_load_ps(P.irradiance[c] + i);
        const __m128i lights = _mm_loadu_si128(reinterpret_cast<const __m128i*>(P.lights + i));
        for (int k = 0; k < max_lights; ++k) {
          const __m128 on = _mm_and_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(lights, _mm_set1_epi32(k))), mask4(P.visible[k] + i));
          E = _mm_add_ps(E, _mm_and_ps(on, _mm_load_ps(P.light_e[k][c] + i)));
        }
        const __m128 reflected = _mm_mul_ps(_mm_set1_ps(kInvPi), _mm_mul_ps(_mm_load_ps(P.albedo[c] + i), E));
        _mm_store_ps(L[c] + i, _mm_add_ps(_mm_load_ps(P.radiance[c] + i), _mm_and_ps(mask4(P.lit + i), reflected)));
      }
  }
};

Renderer::Renderer(const Scene& scene, const Rig& rig, const RenderOptions& options)
    : rig_(rig), options_(options) {
  VILIVO_CHECK(options.shadowed_lamps >= 0 && options.shadowed_lamps <= 8);
  FlushDenormals ftz;
  impl_ = std::make_unique<Impl>(scene, rig, options.lamp_radius, options.allow_avx512);
}

Renderer::~Renderer() = default;

double Renderer::bvhBuildMilliseconds() const { return impl_->bvh.buildMilliseconds(); }

// One camera's part of a frame: where it is, where its images go, and its tiles of 16 x 4
// pixels (four packets side by side), the renderer's work items.
struct Renderer::CameraJob {
  const CameraRays* rays = nullptr;
  Eigen::Matrix3f R;  // camera to world
  Eigen::Vector3f o;  // camera centre, world
  float theta_max = 0.0f;
  uint64_t noise_prefix = 0;
  int tiles_x = 0, tiles = 0;
  CameraImages* out = nullptr;
};

Renderer::CameraJob Renderer::cameraJob(size_t camera, const Eigen::Isometry3d& T_W_B,
                                        uint64_t frame_index, CameraImages* out) const {
  const RigCamera& cam = rig_.cameras.at(camera);
  CameraJob job;
  job.rays = &impl_->rays[impl_->camera_rays[camera]];
  const int W = job.rays->width(), H = job.rays->height();
  out->camera = cam.name;
  // Not cleared here: renderTiles writes every pixel, the dead ones (outside the lens) black, in
  // parallel instead of before the work starts.
  out->rgb.create(H, W, CV_8UC3);
  out->label.create(H, W, CV_8UC1);
  if (options_.depth) out->range_mm.create(H, W, CV_16UC1);
  job.out = out;
  const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C;
  job.R = T_W_C.linear().cast<float>();
  job.o = T_W_C.translation().cast<float>();
  job.theta_max = static_cast<float>(cam.model->maxTheta());
  job.noise_prefix = SensorModel::noisePrefix(options_.seed, frame_index, camera);
  job.tiles_x = (W + kTileWidth - 1) / kTileWidth;
  job.tiles = job.tiles_x * ((H + 3) / 4);
  return job;
}

void Renderer::renderTiles(const CameraJob& job, int first, int last, RenderStats* stats) const {
  FlushDenormals ftz;
  const Impl& impl = *impl_;
  const RenderOptions& opt = options_;
  const CameraRays& rays = *job.rays;
  const int W = rays.width();
  const Eigen::Matrix3f& R = job.R;
  const float theta_max = job.theta_max;
  const uint64_t noise_prefix = job.noise_prefix;
  CameraImages& out = *job.out;
  const int tiles_x = job.tiles_x;
  uint64_t n_primary = 0, n_shadow = 0;
  const bool avx512 = impl.avx512;
  // Two packets in flight: packet j is traced and its texels addressed (prefetched) before the
  // shading of packet j - 1 finishes, so that the texels arrive while the CPU traces rays.
  Packet packets[2];
  Impl::initPacket(job.o, &packets[0]);
  Impl::initPacket(job.o, &packets[1]);
  Packet* pending = nullptr;
  const auto finish = [&](Packet& P) {
    impl.albedo(&P);
    if (opt.lighting) {
      impl.light(opt.shadowed_lamps, &P);
      n_shadow += impl.shadows(avx512, &P);
    }
    // The sensor, on the live lanes: their radiance moved down over the dead ones, in place.
    SensorModel::Pixels pixels;
    Impl::integrate(P, opt.lighting, avx512, pixels.radiance);
    const CameraRays::Block& block = rays.block(P.x[0] / 4, P.y[0] / 4);
    for (int i = 0; i < kPacket; ++i) {
      if (!P.valid[i]) continue;
      const int x = P.x[i], y = P.y[i], k = pixels.count++;
      if (k != i)
        for (int c = 0; c < 3; ++c) pixels.radiance[c][k] = pixels.radiance[c][i];
      pixels.theta[k] = block.theta[i];
      pixels.index[k] = static_cast<uint64_t>(y) * W + x;
      pixels.bgr[k] = out.rgb.ptr<uint8_t>(y) + 3 * x;
      out.label.at<uint8_t>(y, x) = P.label[i];
      if (opt.depth)
        out.range_mm.at<uint16_t>(y, x) = P.rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID
                                              ? 0
                                              : static_cast<uint16_t>(std::min(65535.0f, std::round(1000.0f * P.rh.ray.tfar[i])));
    }
    opt.sensor.exposePixels(theta_max, noise_prefix, &pixels, avx512);
  };
  for (int j = 4 * first; j != 4 * last; ++j) {
    const int tile = j / 4, sub = j % 4;
    const int tx = (tile % tiles_x) * kTileWidth, ty = (tile / tiles_x) * 4;
    Packet& P = packets[j & 1];
    const int active = Impl::generate(rays, R, tx + 4 * sub, ty, avx512, &P);
    if (active < kPacket && tx + 4 * sub < W && ty < rays.height()) {
      // The block's pixels outside the lens: black, invalid, no range.
      for (int i = 0; i < kPacket; ++i) {
        const int x = P.x[i], y = P.y[i];
        if (P.valid[i] || x >= W || y >= rays.height()) continue;
        uint8_t* bgr = out.rgb.ptr<uint8_t>(y) + 3 * x;
        bgr[0] = bgr[1] = bgr[2] = 0;
        out.label.at<uint8_t>(y, x) = 0;
        if (opt.depth) out.range_mm.at<uint16_t>(y, x) = 0;
      }
    }
    if (active > 0) {
      n_primary += active;
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect16(P.valid, impl.bvh.handle(), &ctx, &P.rh);
      impl.surface(&P);
    }
    if (pending) finish(*pending);
    pending = active > 0 ? &P : nullptr;
  }
  if (pending) finish(*pending);
  stats->primary_rays += n_primary;
  stats->shadow_rays += n_shadow;
}

CameraImages Renderer::renderCamera(size_t camera, const Eigen::Isometry3d& T_W_B,
                                    uint64_t frame_index, RenderStats* stats) const {
  CameraImages out;
  const CameraJob job = cameraJob(camera, T_W_B, frame_index, &out);
  std::atomic<uint64_t> primary{0}, shadow{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, job.tiles), [&](const tbb::blocked_range<int>& r) {
    RenderStats s;
    renderTiles(job, r.begin(), r.end(), &s);
    primary += s.primary_rays;
    shadow += s.shadow_rays;
  });
  if (stats) {
    stats->primary_rays += primary;
    stats->shadow_rays += shadow;
  }
  return out;
}

cv::Mat Renderer::newFreeSpace() const {
  const int N = BevGrid(rig_.vehicle.footprintCentre()).size();
  return cv::Mat(N, N, CV_8UC1, cv::Scalar(kBevOccupied));
}

// A vertical ray down from the clearance height above each cell's ground point; the cells under
// the vehicle are its own.
void Renderer::freeSpaceRows(const Eigen::Isometry3d& T_W_B, int first, int last,
                             cv::Mat* free_space) const {
  FlushDenormals ftz;
  const VehicleParams& v = rig_.vehicle;
  const BevGrid grid(v.footprintCentre());
  const int N = grid.size();
  cv::Mat& out = *free_space;
  const float top = options_.free_space_clearance;
  const Impl& impl = *impl_;
  RTCIntersectContext ctx;
  for (int row = first; row != last; ++row) {
    for (int col0 = 0; col0 < N; col0 += kPacket) {
      alignas(64) RTCRayHit16 rh;
      alignas(64) int valid[kPacket];
      for (int i = 0; i < kPacket; ++i) {
        const int col = col0 + i;
        valid[i] = 0;
        rh.ray.tnear[i] = 0.0f;
        rh.ray.tfar[i] = -kInf;
        rh.ray.mask[i] = kMaskFreeSpace;
        rh.ray.flags[i] = 0;
        rh.ray.time[i] = 0.0f;
        rh.ray.id[i] = i;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        if (col >= N) continue;
        const Eigen::Vector2d p_B = grid.pixelToBase(Eigen::Vector2d(col, row));
        if (p_B.x() >= -v.rear_overhang && p_B.x() <= v.length - v.rear_overhang &&
            std::abs(p_B.y()) <= 0.5 * v.width) {
          out.at<uint8_t>(row, col) = kBevEgo;
          continue;
        }
        const Eigen::Vector3d o_W = T_W_B * Eigen::Vector3d(p_B.x(), p_B.y(), top);
        const Eigen::Vector3d d_W = T_W_B.linear() * Eigen::Vector3d(0, 0, -1);
        rh.ray.org_x[i] = static_cast<float>(o_W.x());
        rh.ray.org_y[i] = static_cast<float>(o_W.y());
        rh.ray.org_z[i] = static_cast<float>(o_W.z());
        rh.ray.dir_x[i] = static_cast<float>(d_W.x());
        rh.ray.dir_y[i] = static_cast<float>(d_W.y());
        rh.ray.dir_z[i] = static_cast<float>(d_W.z());
        rh.ray.tfar[i] = top + 1.0f;
        valid[i] = -1;
      }
      rtcInitIntersectContext(&ctx);
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect16(valid, impl.bvh.handle(), &ctx, &rh);
      for (int i = 0; i < kPacket; ++i) {
        if (!valid[i] || rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        if (isFreeSpace(impl.scene.meshes[rh.hit.geomID[i]].semantic_class))
          out.at<uint8_t>(row, col0 + i) = kBevFree;
      }
    }
  }
}

cv::Mat Renderer::freeSpace(const Eigen::Isometry3d& T_W_B) const {
  cv::Mat out = newFreeSpace();
  tbb::parallel_for(tbb::blocked_range<int>(0, out.rows), [&](const tbb::blocked_range<int>& r) {
    freeSpaceRows(T_W_B, r.begin(), r.end(), &out);
  });
  return out;
}

RenderedFrame Renderer::render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index) const {
  return render(T_W_B, frame_index, nullptr);
}

// The four cameras' tiles and the free space's rows are one range of work items, so that both
// threads stay busy to the end of the frame rather than to the end of each camera.
RenderedFrame Renderer::render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                               RenderStats* stats) const {
  RenderedFrame f;
  f.cameras.resize(rig_.cameras.size());
  std::vector<CameraJob> jobs;
  std::vector<int> first_item{0};  // of each camera, then of the free space
  for (size_t c = 0; c < rig_.cameras.size(); ++c) {
    jobs.push_back(cameraJob(c, T_W_B, frame_index, &f.cameras[c]));
    first_item.push_back(first_item.back() + jobs.back().tiles);
  }
  if (options_.free_space) f.free_space = newFreeSpace();
  const int items = first_item.back() + f.free_space.rows;
  std::atomic<uint64_t> primary{0}, shadow{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, items), [&](const tbb::blocked_range<int>& r) {
    RenderStats s;
    for (int item = r.begin(); item < r.end();) {
      const size_t c = std::upper_bound(first_item.begin(), first_item.end(), item) - first_item.begin() - 1;
      if (c < jobs.size()) {
        const int last = std::min(r.end(), first_item[c + 1]);
        renderTiles(jobs[c], item - first_item[c], last - first_item[c], &s);
        item = last;
      } else {
        freeSpaceRows(T_W_B, item - first_item.back(), r.end() - first_item.back(), &f.free_space);
        item = r.end();
      }
    }
    primary += s.primary_rays;
    shadow += s.shadow_rays;
  });
  if (stats) {
    stats->primary_rays += primary;
    stats->shadow_rays += shadow;
  }
  return f;
}

}  // namespace vilivo::sim
