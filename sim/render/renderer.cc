#include "sim/render/renderer.h"

// The shading's lane arithmetic once for every SIMD target (Highway's foreach_target): each lane
// the same IEEE operations in the same order on every target, so the same bytes (the kernels
// below; docs/renderer.md, "Determinism").
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "sim/render/renderer.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <embree3/rtcore.h>
#include <hwy/cache_control.h>
#include <hwy/highway.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

#include "sim/render/embree_scene.h"
#include "sim/render/ground_cover.h"
#include "sim/render/fisheye_rays.h"
#include "sim/render/texture.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/error.h"
#include "vilivo/core/simd.h"

#ifndef VILIVO_SIM_RENDERER_ONCE
#define VILIVO_SIM_RENDERER_ONCE
namespace vilivo::sim::render {

constexpr int kPacket = 16;         // rays per Embree packet: a 4 x 4 block of pixels
constexpr int kTileWidth = 16;      // a work item: four packets side by side, 16 x 4 pixels,
                                    // whose rays lie one after the other in CameraRays
static_assert(kPacket <= SensorModel::Pixels::kMax, "a packet is one sensor batch");
constexpr float kInvPi = 0.318309886f;
constexpr float kPi = 3.14159265f;
constexpr float kInf = std::numeric_limits<float>::infinity();


// A textured lane's sampler key, by which texture batches group lanes: texture << 4 | wrap_s << 2
// | wrap_t.
int samplerKey(const Material& m) {
  return m.base_colour_texture << 4 | static_cast<int>(m.wrap_s) << 2 | static_cast<int>(m.wrap_t);
}
int samplerTexture(int key) { return key >> 4; }
WrapMode samplerWrapS(int key) { return static_cast<WrapMode>((key >> 2) & 3); }
WrapMode samplerWrapT(int key) { return static_cast<WrapMode>(key & 3); }

// The lamps that light a point, found through a horizontal grid of cells a quarter of the
// largest range wide: each cell lists every lamp whose range reaches into it, as columns
// (position, squared range, intensity) padded to a multiple of four, tested four at a time. A garage pixel meets about a dozen candidates and is lit by about nine.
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

  struct Cell {
    size_t first = 0, count = 0;  // columns, a multiple of four
  };
  // The cell that holds p, or null beyond every range (the kernels' LampLights sums its lamps).
  const Cell* cellAt(const float p[3]) const {
    if (cells_.empty()) return nullptr;
    const float fx = (p[0] - lo_.x()) / cell_, fy = (p[1] - lo_.y()) / cell_;
    if (!(fx >= 0.0f && fy >= 0.0f && fx < nx_ && fy < ny_)) return nullptr;
    return &cells_[static_cast<size_t>(static_cast<int>(fy)) * nx_ + static_cast<int>(fx)];
  }

  // The columns, read by the kernels.
  template <typename T>
  using Aligned = std::vector<T, Eigen::aligned_allocator<T>>;
  const std::vector<PointLight>& lamps_;
  Aligned<float> x_, y_, z_, r2_, ir_, ig_, ib_, isum_;
  std::vector<int> lamp_;

 private:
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

  std::vector<Cell> cells_;
  Eigen::Vector2f lo_ = Eigen::Vector2f::Zero();
  float cell_ = 1.0f;
  int nx_ = 0, ny_ = 0;
};

// One 4 x 4 block of pixels, traced and shaded together. The shading keeps Embree's layout, one
// array of 16 lanes per quantity, so that each step is a loop over lanes a vector at a time; only
// what a hit indexes (mesh data, texels, lamps) is gathered lane by lane. Sums of three products
// are written as Eigen's dot() adds them, x0 + (x1 + x2).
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
  bool smooth[kPacket];                      // a smooth dielectric: it mirrors the sky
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

}  // namespace vilivo::sim::render
#endif

HWY_BEFORE_NAMESPACE();
namespace vilivo::sim::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace vilivo::sim::render;

// Each step below runs over the packet's 16 lanes a vector at a time (Lanes(D) divides 16 on every
// target), each lane's IEEE operations those of one lane at a time, in the same order; a sign
// flip is a multiplication by -1 (exact).
using D = hn::CappedTag<float, kPacket>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;
using M = hn::Mask<D>;

// a0 b0 + (a1 b1 + a2 b2): the order of Eigen's dot(), so that lanes match scalar code.
HWY_INLINE V dot3(V a0, V a1, V a2, V b0, V b1, V b2) {
  return hn::Add(hn::Mul(a0, b0), hn::Add(hn::Mul(a1, b1), hn::Mul(a2, b2)));
}

// Lanes i .. i + Lanes(D) - 1 of a bool array as a mask.
HWY_INLINE M boolMask(const bool* b) {
  const DI di;
  const hn::Rebind<uint8_t, DI> d8;
  static_assert(sizeof(bool) == 1, "bools are bytes");
  uint8_t bytes[kPacket];
  std::memcpy(bytes, b, hn::Lanes(di));
  return hn::RebindMask(D(), hn::Ne(hn::PromoteTo(di, hn::LoadU(d8, bytes)), hn::Zero(di)));
}

// The primary rays of the block at (bx, by) (r: camera to world), their differentials; returns
// how many are live. The packet holds initPacket()'s fields for this camera.
int GenerateRays(const CameraRays& rays, const float r[3][3], int bx, int by, Packet* P) {
  const D d;
  const DI di;
  const CameraRays::Block& B = rays.block(bx / 4, by / 4);
  // The blocks of a row lie one after the other; the table is far larger than the caches, so
  // fetch two packets ahead (the hardware prefetcher does not keep up beside the texels).
  const char* ahead = reinterpret_cast<const char*>(&B + 2);
  if (bx + 8 < rays.width())
    for (size_t line = 0; line < sizeof(CameraRays::Block); line += 64) hwy::Prefetch(ahead + line);
  RTCRayHit16& rh = P->rh;
  float* dir[3] = {rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
  float* ddx[3] = {P->ddx[0], P->ddx[1], P->ddx[2]};
  float* ddy[3] = {P->ddy[0], P->ddy[1], P->ddy[2]};
  int active = 0;
  const VI none = hn::Set(di, static_cast<int>(RTC_INVALID_GEOMETRY_ID));
  for (int i = 0; i < kPacket; i += static_cast<int>(hn::Lanes(d))) {
    for (size_t k = 0; k < hn::Lanes(d); ++k) {  // rows of four pixels
      P->x[i + k] = bx + static_cast<int>((i + k) % 4);
      P->y[i + k] = by + static_cast<int>((i + k) / 4);
    }
    const M valid = boolMask(B.valid + i);
    hn::StoreU(hn::VecFromMask(di, hn::RebindMask(di, valid)), di, P->valid + i);
    active += static_cast<int>(hn::CountTrue(d, valid));
    hn::StoreU(hn::IfThenElse(valid, hn::Set(d, kInf), hn::Set(d, -kInf)), d, rh.ray.tfar + i);  // inactive lanes
    hn::StoreU(none, di, reinterpret_cast<int*>(rh.hit.geomID) + i);
    hn::StoreU(none, di, reinterpret_cast<int*>(rh.hit.instID[0]) + i);
    // Camera to world; invalid lanes hold zero bearings.
    const auto rotate = [&](const float v[3][kPacket], float* const out[3]) {
      const V v0 = hn::LoadU(d, v[0] + i), v1 = hn::LoadU(d, v[1] + i), v2 = hn::LoadU(d, v[2] + i);
      for (int c = 0; c < 3; ++c)
        hn::StoreU(dot3(hn::Set(d, r[c][0]), hn::Set(d, r[c][1]), hn::Set(d, r[c][2]), v0, v1, v2), d, out[c] + i);
    };
    rotate(B.bearing, dir);
    rotate(B.d_dx, ddx);
    rotate(B.d_dy, ddy);
  }
  return active;
}

// surround()'s gather of the hits' mesh data: label, lit, the interpolated normal (where the mesh
// has normals), the geometric normal, albedo and emission, and for textured lanes the sampler key,
// the interpolated texture coordinates and d(u, v)/dp; what a miss leaves elsewhere. A vector of
// lanes at a time: each mesh and each triangle the lanes hit looked up once and its data put into
// its lanes (the interpolations as the scalar code's, (bw a + bu b) + bv c).
void GatherHits(const Scene& scene, const EmbreeScene& bvh, Packet* P, bool has_normals[kPacket],
                int sampler[kPacket], float uv[2][kPacket], float duv_dp[6][kPacket]) {
  const D d;
  const DI di;
  const hn::Rebind<uint8_t, DI> d8;
  const RTCRayHit16& rh = P->rh;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  const auto bools = [&](M m) { return hn::TruncateTo(d8, hn::BitCast(hn::RebindToUnsigned<DI>(), hn::IfThenElseZero(hn::RebindMask(di, m), hn::Set(di, 1)))); };
  for (int i = 0; i < kPacket; i += static_cast<int>(hn::Lanes(d))) {
    const VI geom = hn::LoadU(di, reinterpret_cast<const int*>(rh.hit.geomID) + i);
    const VI prim = hn::LoadU(di, reinterpret_cast<const int*>(rh.hit.primID) + i);
    auto left = hn::RebindMask(d, hn::And(hn::Ne(hn::LoadU(di, P->valid + i), hn::Zero(di)),
                                          hn::Ne(geom, hn::Set(di, static_cast<int>(RTC_INVALID_GEOMETRY_ID)))));
    const V bu = hn::LoadU(d, rh.hit.u + i), bv = hn::LoadU(d, rh.hit.v + i);
    const V bw = hn::Sub(hn::Sub(one, bu), bv);
    V n[3] = {zero, zero, zero}, ng[3] = {zero, zero, zero}, albedo[3] = {zero, zero, zero};
    V radiance[3] = {zero, zero, zero}, t_uv[2] = {zero, zero}, Mv[6] = {zero, zero, zero, zero, zero, zero};
    VI label = hn::Set(di, static_cast<int>(SemanticClass::kSky)), key = hn::Set(di, -1);
    M lit = hn::FirstN(d, 0), normals = hn::FirstN(d, 0), smooth = hn::FirstN(d, 0);
    const auto interpolate = [&](float a, float b, float c) {
      return hn::Add(hn::Add(hn::Mul(bw, hn::Set(d, a)), hn::Mul(bu, hn::Set(d, b))), hn::Mul(bv, hn::Set(d, c)));
    };
    while (!hn::AllFalse(d, left)) {
      const unsigned g = rh.hit.geomID[i + hn::FindFirstTrue(d, left)];
      const M in_mesh = hn::And(left, hn::RebindMask(d, hn::Eq(geom, hn::Set(di, static_cast<int>(g)))));
      left = hn::AndNot(in_mesh, left);
      const Mesh& mesh = scene.meshes[g];
      label = hn::IfThenElse(hn::RebindMask(di, in_mesh), hn::Set(di, static_cast<int>(mesh.semantic_class)), label);
      if (mesh.semantic_class == SemanticClass::kSky) continue;  // no shading, no shadows
      lit = hn::Or(lit, in_mesh);
      const Material* mat = mesh.material >= 0 ? &scene.materials[mesh.material] : nullptr;
      const bool textured = mat && mat->base_colour_texture >= 0 && !mesh.uvs.empty();
      const Eigen::Vector3f a = mat ? mat->base_colour : Eigen::Vector3f::Ones();
      for (int c = 0; c < 3; ++c) {
        albedo[c] = hn::IfThenElse(in_mesh, hn::Set(d, a[c]), albedo[c]);
        radiance[c] = hn::IfThenElse(in_mesh, hn::Set(d, mat ? mat->emissive[c] : 0.0f), radiance[c]);
      }
      if (!mesh.normals.empty()) normals = hn::Or(normals, in_mesh);
      if (mat && mat->roughness < kSmoothRoughness) smooth = hn::Or(smooth, in_mesh);
      if (textured) key = hn::IfThenElse(hn::RebindMask(di, in_mesh), hn::Set(di, samplerKey(*mat)), key);
      for (M tri_left = in_mesh; !hn::AllFalse(d, tri_left);) {
        const unsigned t = rh.hit.primID[i + hn::FindFirstTrue(d, tri_left)];
        const M tri = hn::And(tri_left, hn::RebindMask(d, hn::Eq(prim, hn::Set(di, static_cast<int>(t)))));
        tri_left = hn::AndNot(tri, tri_left);
        const Eigen::Vector3f& g_n = bvh.geometricNormal(g, t);
        for (int c = 0; c < 3; ++c) ng[c] = hn::IfThenElse(tri, hn::Set(d, g_n[c]), ng[c]);
        const uint32_t* v = &mesh.indices[3 * t];
        if (!mesh.normals.empty()) {
          const Eigen::Vector3f &n0 = mesh.normals[v[0]], &n1 = mesh.normals[v[1]], &n2 = mesh.normals[v[2]];
          for (int c = 0; c < 3; ++c) n[c] = hn::IfThenElse(tri, interpolate(n0[c], n1[c], n2[c]), n[c]);
        }
        if (textured) {
          const Eigen::Vector2f &t0 = mesh.uvs[v[0]], &t1 = mesh.uvs[v[1]], &t2 = mesh.uvs[v[2]];
          for (int c = 0; c < 2; ++c) t_uv[c] = hn::IfThenElse(tri, interpolate(t0[c], t1[c], t2[c]), t_uv[c]);
          const Eigen::Matrix<float, 2, 3>& dm = bvh.dUvDp(g, t);
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 3; ++c) Mv[3 * r + c] = hn::IfThenElse(tri, hn::Set(d, dm(r, c)), Mv[3 * r + c]);
        }
      }
    }
    uint8_t lit_bytes[kPacket], normal_bytes[kPacket], smooth_bytes[kPacket];
    hn::StoreU(bools(lit), d8, lit_bytes);
    hn::StoreU(bools(normals), d8, normal_bytes);
    hn::StoreU(bools(smooth), d8, smooth_bytes);
    for (size_t k = 0; k < hn::Lanes(d); ++k) {
      P->lit[i + k] = lit_bytes[k] != 0;
      has_normals[i + k] = normal_bytes[k] != 0;
      P->smooth[i + k] = smooth_bytes[k] != 0;
    }
    hn::StoreU(hn::TruncateTo(d8, hn::BitCast(hn::RebindToUnsigned<DI>(), label)), d8, P->label + i);
    hn::StoreU(key, di, sampler + i);
    for (int c = 0; c < 3; ++c) {
      hn::StoreU(n[c], d, P->n[c] + i);
      hn::StoreU(ng[c], d, P->ng[c] + i);
      hn::StoreU(albedo[c], d, P->albedo[c] + i);
      hn::StoreU(radiance[c], d, P->radiance[c] + i);
    }
    for (int c = 0; c < 2; ++c) hn::StoreU(t_uv[c], d, uv[c] + i);
    for (int c = 0; c < 6; ++c) hn::StoreU(Mv[c], d, duv_dp[c] + i);
  }
}

// surface()'s lane arithmetic: the sky where the ray escapes, the normals facing the camera, the
// hit points and the footprints' texture-space axes (du/dx, dv/dx, du/dy, dv/dy).
void SurfaceLanes(const Scene& scene, const bool has_normals[kPacket], const float duv_dp[6][kPacket], Packet* P,
                  float duv[4][kPacket]) {
  const D d;
  const RTCRayHit16& rh = P->rh;
  const V zero = hn::Zero(d), minus = hn::Set(d, -1.0f), plus = hn::Set(d, 1.0f);
  const auto load = [&](const float* p) { return hn::LoadU(d, p); };
  for (int i = 0; i < kPacket; i += static_cast<int>(hn::Lanes(d))) {
    const V dx = load(rh.ray.dir_x + i), dy = load(rh.ray.dir_y + i), dz = load(rh.ray.dir_z + i);
    const M lit = boolMask(P->lit + i);
    // The sky, for lanes that see it: sqrt(max(dz, 0)), 0 where dz is not above 0.
    const V s = hn::Sqrt(hn::IfThenElseZero(hn::Gt(dz, zero), dz));
    const M below_horizon = hn::Lt(dz, zero);
    for (int c = 0; c < 3; ++c) {
      const V h = hn::Set(d, scene.sky_horizon[c]), z = hn::Set(d, scene.sky_zenith[c]);
      const V sky = hn::IfThenElse(below_horizon, hn::Mul(hn::Set(d, 0.6f), h), hn::Add(h, hn::Mul(s, hn::Sub(z, h))));
      hn::StoreU(hn::IfThenElse(lit, load(P->radiance[c] + i), sky), d, P->radiance[c] + i);
    }
    V gx = load(P->ng[0] + i), gy = load(P->ng[1] + i), gz = load(P->ng[2] + i);
    const V g_sign = hn::IfThenElse(hn::Gt(dot3(gx, gy, gz, dx, dy, dz), zero), minus, plus);
    gx = hn::Mul(g_sign, gx);
    gy = hn::Mul(g_sign, gy);
    gz = hn::Mul(g_sign, gz);
    const V mx = load(P->n[0] + i), my = load(P->n[1] + i), mz = load(P->n[2] + i);
    const V len = hn::Sqrt(dot3(mx, my, mz, mx, my, mz));
    const M normalised = hn::And(boolMask(has_normals + i), hn::Gt(len, zero));
    V nx = hn::IfThenElse(normalised, hn::Div(mx, len), gx);
    V ny = hn::IfThenElse(normalised, hn::Div(my, len), gy);
    V nz = hn::IfThenElse(normalised, hn::Div(mz, len), gz);
    const V n_sign = hn::IfThenElse(hn::Lt(dot3(nx, ny, nz, gx, gy, gz), zero), minus, plus);
    nx = hn::Mul(n_sign, nx);
    ny = hn::Mul(n_sign, ny);
    nz = hn::Mul(n_sign, nz);
    hn::StoreU(nx, d, P->n[0] + i);
    hn::StoreU(ny, d, P->n[1] + i);
    hn::StoreU(nz, d, P->n[2] + i);
    hn::StoreU(gx, d, P->ng[0] + i);
    hn::StoreU(gy, d, P->ng[1] + i);
    hn::StoreU(gz, d, P->ng[2] + i);
    const V t = load(rh.ray.tfar + i);
    hn::StoreU(hn::Add(load(rh.ray.org_x + i), hn::Mul(t, dx)), d, P->p[0] + i);
    hn::StoreU(hn::Add(load(rh.ray.org_y + i), hn::Mul(t, dy)), d, P->p[1] + i);
    hn::StoreU(hn::Add(load(rh.ray.org_z + i), hn::Mul(t, dz)), d, P->p[2] + i);
    // The footprint's texture-space axes; none where the ray grazes the surface (or dn is NaN).
    const V dn = dot3(dx, dy, dz, gx, gy, gz);
    const M grazing = hn::Not(hn::Gt(hn::Abs(dn), hn::Set(d, 1e-6f)));
    const V ax = load(P->ddx[0] + i), ay = load(P->ddx[1] + i), az = load(P->ddx[2] + i);
    const V bx = load(P->ddy[0] + i), by = load(P->ddy[1] + i), bz = load(P->ddy[2] + i);
    const V kx = hn::Div(dot3(ax, ay, az, gx, gy, gz), dn);
    const V ky = hn::Div(dot3(bx, by, bz, gx, gy, gz), dn);
    const V px = hn::Mul(t, hn::Sub(ax, hn::Mul(kx, dx)));
    const V py = hn::Mul(t, hn::Sub(ay, hn::Mul(kx, dy)));
    const V pz = hn::Mul(t, hn::Sub(az, hn::Mul(kx, dz)));
    const V qx = hn::Mul(t, hn::Sub(bx, hn::Mul(ky, dx)));
    const V qy = hn::Mul(t, hn::Sub(by, hn::Mul(ky, dy)));
    const V qz = hn::Mul(t, hn::Sub(bz, hn::Mul(ky, dz)));
    const V inf = hn::Set(d, kInf);
    const V m0 = load(duv_dp[0] + i), m1 = load(duv_dp[1] + i), m2 = load(duv_dp[2] + i);
    const V m3 = load(duv_dp[3] + i), m4 = load(duv_dp[4] + i), m5 = load(duv_dp[5] + i);
    hn::StoreU(hn::IfThenElse(grazing, inf, dot3(m0, m1, m2, px, py, pz)), d, duv[0] + i);
    hn::StoreU(hn::IfThenElse(grazing, inf, dot3(m3, m4, m5, px, py, pz)), d, duv[1] + i);
    hn::StoreU(hn::IfThenElse(grazing, inf, dot3(m0, m1, m2, qx, qy, qz)), d, duv[2] + i);
    hn::StoreU(hn::IfThenElse(grazing, inf, dot3(m3, m4, m5, qx, qy, qz)), d, duv[3] + i);
  }
}

// light()'s sky, ambient and suns: the sky hemisphere by how much the surface faces up, the
// ambient term, and the first sun that a lit point faces as light slot 0.
void SkyAndSuns(const Scene& scene, Packet* P) {
  const D d;
  const DI di;
  const V one = hn::Set(d, 1.0f), half = hn::Set(d, 0.5f), zero = hn::Zero(d);
  for (int i = 0; i < kPacket; i += static_cast<int>(hn::Lanes(d))) {
    const V up = hn::Mul(half, hn::Add(one, hn::LoadU(d, P->n[2] + i)));
    const V down_half = hn::Mul(hn::Sub(one, up), half);
    for (int c = 0; c < 3; ++c)
      hn::StoreU(hn::Add(hn::Set(d, scene.ambient[c]),
                        hn::Mul(hn::Set(d, kPi), hn::Add(hn::Mul(up, hn::Set(d, scene.sky_zenith[c])),
                                                         hn::Mul(down_half, hn::Set(d, scene.sky_horizon[c]))))),
                d, P->irradiance[c] + i);
    VI lights = hn::Zero(di);
    V e[3] = {zero, zero, zero}, dir[3] = {zero, zero, zero}, dist = zero;
    const M surface = boolMask(P->lit + i);
    const V n[3] = {hn::LoadU(d, P->n[0] + i), hn::LoadU(d, P->n[1] + i), hn::LoadU(d, P->n[2] + i)};
    const V ng[3] = {hn::LoadU(d, P->ng[0] + i), hn::LoadU(d, P->ng[1] + i), hn::LoadU(d, P->ng[2] + i)};
    for (const DirectionalLight& sun : scene.suns) {
      const V l[3] = {hn::Set(d, sun.direction_to_light.x()), hn::Set(d, sun.direction_to_light.y()),
                      hn::Set(d, sun.direction_to_light.z())};
      const V c = dot3(n[0], n[1], n[2], l[0], l[1], l[2]);
      const V cg = dot3(ng[0], ng[1], ng[2], l[0], l[1], l[2]);
      const M lit = hn::And(hn::And(surface, hn::RebindMask(d, hn::Eq(lights, hn::Zero(di)))),
                            hn::And(hn::Gt(c, zero), hn::Gt(cg, zero)));
      for (int k = 0; k < 3; ++k) {
        e[k] = hn::IfThenElse(lit, hn::Mul(c, hn::Set(d, sun.irradiance[k])), e[k]);
        dir[k] = hn::IfThenElse(lit, l[k], dir[k]);
      }
      dist = hn::IfThenElse(lit, hn::Set(d, kInf), dist);
      lights = hn::IfThenElse(hn::RebindMask(di, lit), hn::Set(di, 1), lights);
    }
    for (int k = 0; k < 3; ++k) {
      hn::StoreU(e[k], d, P->light_e[0][k] + i);
      hn::StoreU(dir[k], d, P->light_dir[0][k] + i);
    }
    hn::StoreU(dist, d, P->light_dist[0] + i);
    hn::StoreU(lights, di, P->lights + i);
  }
}

// The lamps at a point (LampGrid's columns of its cell, four at a time): adds to *total the
// irradiance of every lamp whose range covers p and whose light meets the front of both the
// shading normal n and the geometric normal ng, and keeps the `keep` strongest of them in
// *strongest. Lamp j of the cell is summed in lane j % 4 and the four lanes added (s0 + s1) +
// (s2 + s3) at the end, on every target; without vectors, lamp by lamp into the four sums.
HWY_INLINE void lampsAt(const LampGrid& grid, const LampGrid::Cell& cell, const float p[3], const float n[3],
                        const float ng[3], int keep, float total[3], LampGrid::Strongest* strongest) {
  strongest->count = 0;
  // Keeps lamp `lamp` of strength S (a lane that is lit and stronger than the weakest kept),
  // in strength order (ties: the earlier lamp first); the weakest drops out.
  const auto insert = [&](int lamp, float S, float W, const float L[3], float dist) {
    if (strongest->count == keep && !(S > strongest->strength[keep - 1])) return;
    int at = std::min(strongest->count, keep - 1);
    while (at > 0 && strongest->strength[at - 1] < S) {
      strongest->strength[at] = strongest->strength[at - 1];
      strongest->irradiance[at] = strongest->irradiance[at - 1];
      strongest->direction[at] = strongest->direction[at - 1];
      strongest->distance[at] = strongest->distance[at - 1];
      --at;
    }
    strongest->strength[at] = S;
    strongest->irradiance[at] = W * grid.lamps_[lamp].intensity;
    strongest->direction[at] = Eigen::Vector3f(L[0], L[1], L[2]);
    strongest->distance[at] = dist;
    strongest->count = std::min(strongest->count + 1, keep);
  };
  float sums[3][4] = {};
#if HWY_TARGET == HWY_SCALAR
  for (size_t i = cell.first; i < cell.first + cell.count; ++i) {
    const int lane = static_cast<int>((i - cell.first) % 4);
    const float dx = grid.x_[i] - p[0], dy = grid.y_[i] - p[1], dz = grid.z_[i] - p[2];
    const float d2 = (dx * dx + dy * dy) + dz * dz;
    if (!(d2 < grid.r2_[i] && d2 >= 1e-8f)) continue;
    const float dist = std::sqrt(d2);
    const float inv = 1.0f / dist;
    const float L[3] = {dx * inv, dy * inv, dz * inv};
    const float c = (n[0] * L[0] + n[1] * L[1]) + n[2] * L[2];
    const float cg = (ng[0] * L[0] + ng[1] * L[1]) + ng[2] * L[2];
    if (!(c > 0.0f && cg > 0.0f)) continue;
    const float w = c / d2;  // cos / d^2
    sums[0][lane] = sums[0][lane] + w * grid.ir_[i];
    sums[1][lane] = sums[1][lane] + w * grid.ig_[i];
    sums[2][lane] = sums[2][lane] + w * grid.ib_[i];
    if (keep <= 0) continue;
    const float strength = w * grid.isum_[i];
    const float floor_strength = strongest->count < keep ? 0.0f : strongest->strength[keep - 1];
    if (strength > floor_strength) insert(grid.lamp_[i], strength, w, L, dist);
  }
#else
  const hn::FixedTag<float, 4> d;
  using V4 = hn::Vec<decltype(d)>;
  const V4 px = hn::Set(d, p[0]), py = hn::Set(d, p[1]), pz = hn::Set(d, p[2]);
  const V4 nx = hn::Set(d, n[0]), ny = hn::Set(d, n[1]), nz = hn::Set(d, n[2]);
  const V4 gx = hn::Set(d, ng[0]), gy = hn::Set(d, ng[1]), gz = hn::Set(d, ng[2]);
  const V4 zero = hn::Zero(d), tiny = hn::Set(d, 1e-8f), one = hn::Set(d, 1.0f);
  V4 sum_r = zero, sum_g = zero, sum_b = zero;
  for (size_t i = cell.first; i < cell.first + cell.count; i += 4) {
    const V4 dx = hn::Sub(hn::LoadU(d, &grid.x_[i]), px);
    const V4 dy = hn::Sub(hn::LoadU(d, &grid.y_[i]), py);
    const V4 dz = hn::Sub(hn::LoadU(d, &grid.z_[i]), pz);
    const V4 d2 = hn::Add(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)), hn::Mul(dz, dz));
    auto ok = hn::And(hn::Lt(d2, hn::LoadU(d, &grid.r2_[i])), hn::Ge(d2, tiny));
    if (hn::AllFalse(d, ok)) continue;
    const V4 dist = hn::Sqrt(d2);
    const V4 inv = hn::Div(one, dist);
    const V4 lx = hn::Mul(dx, inv), ly = hn::Mul(dy, inv), lz = hn::Mul(dz, inv);
    const V4 c = hn::Add(hn::Add(hn::Mul(nx, lx), hn::Mul(ny, ly)), hn::Mul(nz, lz));
    const V4 cg = hn::Add(hn::Add(hn::Mul(gx, lx), hn::Mul(gy, ly)), hn::Mul(gz, lz));
    ok = hn::And(ok, hn::And(hn::Gt(c, zero), hn::Gt(cg, zero)));
    if (hn::AllFalse(d, ok)) continue;
    const V4 w = hn::IfThenElseZero(ok, hn::Div(c, d2));  // cos / d^2, 0 where unlit
    sum_r = hn::Add(sum_r, hn::Mul(w, hn::LoadU(d, &grid.ir_[i])));
    sum_g = hn::Add(sum_g, hn::Mul(w, hn::LoadU(d, &grid.ig_[i])));
    sum_b = hn::Add(sum_b, hn::Mul(w, hn::LoadU(d, &grid.ib_[i])));
    if (keep <= 0) continue;
    // Lanes stronger than the weakest kept (or any, while fewer are kept).
    const V4 strength = hn::Mul(w, hn::LoadU(d, &grid.isum_[i]));
    const float floor_strength = strongest->count < keep ? 0.0f : strongest->strength[keep - 1];
    const auto better = hn::And(ok, hn::Gt(strength, hn::Set(d, floor_strength)));
    if (hn::AllFalse(d, better)) continue;
    HWY_ALIGN float S[4], W[4], L[3][4], Dist[4];
    hn::StoreU(strength, d, S);
    hn::StoreU(w, d, W);
    hn::StoreU(lx, d, L[0]);
    hn::StoreU(ly, d, L[1]);
    hn::StoreU(lz, d, L[2]);
    hn::StoreU(dist, d, Dist);
    HWY_ALIGN int32_t B[4];
    const hn::FixedTag<int32_t, 4> di;
    hn::StoreU(hn::VecFromMask(di, hn::RebindMask(di, better)), di, B);
    for (int k = 0; k < 4; ++k) {
      if (!B[k]) continue;
      const float Lk[3] = {L[0][k], L[1][k], L[2][k]};
      insert(grid.lamp_[i + k], S[k], W[k], Lk, Dist[k]);
    }
  }
  hn::StoreU(sum_r, d, sums[0]);
  hn::StoreU(sum_g, d, sums[1]);
  hn::StoreU(sum_b, d, sums[2]);
#endif
  for (int c = 0; c < 3; ++c) total[c] = total[c] + ((sums[c][0] + sums[c][1]) + (sums[c][2] + sums[c][3]));
}

// light()'s lamps: the strongest `shadowed_lamps` as lights for shadow rays, the others summed.
void LampLights(const LampGrid& grid, int shadowed_lamps, Packet* P) {
  for (int i = 0; i < kPacket; ++i) {
    if (!P->lit[i]) continue;
    const float n[3] = {P->n[0][i], P->n[1][i], P->n[2][i]};
    const float ng[3] = {P->ng[0][i], P->ng[1][i], P->ng[2][i]};
    const float p[3] = {P->p[0][i], P->p[1][i], P->p[2][i]};
    const LampGrid::Cell* cell = grid.cellAt(p);
    if (!cell) continue;  // beyond every range
    float total[3] = {0.0f, 0.0f, 0.0f};
    LampGrid::Strongest strongest;
    lampsAt(grid, *cell, p, n, ng, shadowed_lamps, total, &strongest);
    for (int k = 0; k < strongest.count; ++k) {
      const int slot = P->lights[i]++;
      for (int c = 0; c < 3; ++c) {
        P->light_e[slot][c][i] = strongest.irradiance[k][c];
        P->light_dir[slot][c][i] = strongest.direction[k][c];
        total[c] -= strongest.irradiance[k][c];
      }
      P->light_dist[slot][i] = strongest.distance[k];
    }
    // Rounding can leave -1e-9 where every lamp was kept.
    for (int c = 0; c < 3; ++c) P->irradiance[c][i] += std::max(total[c], 0.0f);
  }
}

// shadows()' ray origins: off the surface by a margin that grows with the distance (float
// precision of the hit), max(t / 1000, 1) as SSE's maxps takes it (1 where t is undefined).
void ShadowOrigins(const Packet& P, float* const origin[3]) {
  const D d;
  const V one = hn::Set(d, 1.0f);
  for (int i = 0; i < kPacket; i += static_cast<int>(hn::Lanes(d))) {
    const V t = hn::Mul(hn::LoadU(d, P.rh.ray.tfar + i), hn::Set(d, 1e-3f));
    const V offset = hn::Mul(hn::Set(d, 2e-3f), hn::IfThenElse(hn::Gt(t, one), t, one));
    for (int c = 0; c < 3; ++c)
      hn::StoreU(hn::Add(hn::LoadU(d, P.p[c] + i), hn::Mul(offset, hn::LoadU(d, P.ng[c] + i))), d, origin[c] + i);
  }
}

// shadows()' rays towards light slot k: the lanes with a k-th light, up to it less a millimetre,
// or unbounded towards a sun; returns how many are live.
int ShadowRays(const Packet& P, int k, int svalid[kPacket], RTCRay16* sr) {
  const D d;
  const DI di;
  int live = 0;
  const V inf = hn::Set(d, kInf);
  for (int i = 0; i < kPacket; i += static_cast<int>(hn::Lanes(d))) {
    const M on = hn::And(boolMask(P.lit + i), hn::RebindMask(d, hn::Gt(hn::LoadU(di, P.lights + i), hn::Set(di, k))));
    hn::StoreU(hn::VecFromMask(di, hn::RebindMask(di, on)), di, svalid + i);
    live += static_cast<int>(hn::CountTrue(d, on));
    const V dist = hn::LoadU(d, P.light_dist[k] + i);
    const M unbounded = hn::Eq(hn::Abs(dist), inf);  // std::isinf
    hn::StoreU(hn::IfThenElse(on, hn::IfThenElse(unbounded, inf, hn::Sub(dist, hn::Set(d, 1e-3f))), hn::Set(d, -kInf)),
              d, sr->tfar + i);
    hn::StoreU(hn::LoadU(d, P.light_dir[k][0] + i), d, sr->dir_x + i);  // unread where off
    hn::StoreU(hn::LoadU(d, P.light_dir[k][1] + i), d, sr->dir_y + i);
    hn::StoreU(hn::LoadU(d, P.light_dir[k][2] + i), d, sr->dir_z + i);
  }
  return live;
}

// integrate()'s lit case: a light a lane lacks or that is shadowed adds +0, which leaves E
// (never -0) as it is.
void IntegrateLights(const Packet& P, int max_lights, float L[3][kPacket]) {
  const D d;
  const DI di;
  for (int i = 0; i < kPacket; i += static_cast<int>(hn::Lanes(d))) {
    const M lit = boolMask(P.lit + i);
    const VI lights = hn::LoadU(di, P.lights + i);
    M on[Packet::kMaxLights];
    for (int k = 0; k < max_lights; ++k)
      on[k] = hn::And(hn::RebindMask(d, hn::Gt(lights, hn::Set(di, k))), boolMask(P.visible[k] + i));
    for (int c = 0; c < 3; ++c) {
      V E = hn::LoadU(d, P.irradiance[c] + i);
      for (int k = 0; k < max_lights; ++k) E = hn::Add(E, hn::IfThenElseZero(on[k], hn::LoadU(d, P.light_e[k][c] + i)));
      const V reflected = hn::Mul(hn::Set(d, kInvPi), hn::Mul(hn::LoadU(d, P.albedo[c] + i), E));
      hn::StoreU(hn::Add(hn::LoadU(d, P.radiance[c] + i), hn::IfThenElseZero(lit, reflected)), d, L[c] + i);
    }
  }
}

}  // namespace vilivo::sim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vilivo::sim {

HWY_EXPORT(GenerateRays);
HWY_EXPORT(GatherHits);
HWY_EXPORT(SurfaceLanes);
HWY_EXPORT(SkyAndSuns);
HWY_EXPORT(LampLights);
HWY_EXPORT(ShadowOrigins);
HWY_EXPORT(ShadowRays);
HWY_EXPORT(IntegrateLights);

using namespace render;

namespace {

// Denormals make traversal slow; Embree wants them flushed in every tracing thread.
struct FlushDenormals {
  FlushDenormals() { flushDenormalsInThisThread(); }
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
  GroundCover cover;  // where footprints() need not look

  Impl(const Scene& s, const Rig& rig, float lamp_radius, float clearance, const std::vector<size_t>& moving)
      : scene(s), bvh(s, moving), lamps(s.lamps, lamp_radius), cover(s, clearance, moving) {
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

  // The primary rays of the block at (bx, by), their differentials; returns how many are live.
  // The packet holds initPacket()'s fields for this camera.
  static int generate(const CameraRays& rays, const Eigen::Matrix3f& R, int bx, int by, Packet* P) {
    if (bx >= rays.width() || by >= rays.height()) return 0;  // a tile's part beyond the image
    float r[3][3];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r[a][b] = R(a, b);
    return HWY_DYNAMIC_DISPATCH(GenerateRays)(rays, r, bx, by, P);
  }

  // The surface at each hit: label, normals facing the camera, the material's albedo and the
  // texture lookups that will filter it (by the footprint: the neighbouring pixels' rays meet the
  // hit's tangent plane at p + dp, and their texture coordinates differ by duv_dp * dp),
  // emission; the sky where the ray escapes.
  void surface(Packet* P) const {
    bool has_normals[kPacket];
    int sampler[kPacket];  // a textured lane's samplerKey(), else -1
    alignas(64) float uv[2][kPacket], duv_dp[6][kPacket];
    HWY_DYNAMIC_DISPATCH(GatherHits)(scene, bvh, P, has_normals, sampler, uv, duv_dp);
    alignas(64) float duv[4][kPacket];  // du/dx, dv/dx, du/dy, dv/dy
    HWY_DYNAMIC_DISPATCH(SurfaceLanes)(scene, has_normals, duv_dp, P, duv);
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
      textures[b.texture].footprint16(n, in, samplerWrapS(key), samplerWrapT(key), &b.footprint);
    }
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
    HWY_DYNAMIC_DISPATCH(SkyAndSuns)(scene, P);
    if (scene.lamps.empty()) return;
    HWY_DYNAMIC_DISPATCH(LampLights)(lamps, shadowed_lamps, P);
  }

  // One packet of shadow rays per light slot; returns how many rays were traced.
  uint64_t shadows(Packet* P) const {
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
    HWY_DYNAMIC_DISPATCH(ShadowOrigins)(*P, origin);
    for (int k = 0; k < max_lights; ++k) {
      alignas(64) int svalid[kPacket];
      std::fill(P->visible[k], P->visible[k] + kPacket, false);
      const int any = HWY_DYNAMIC_DISPATCH(ShadowRays)(*P, k, svalid, &sr);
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

  // A smooth dielectric's mirror image of the sky: the ray reflected about the shading normal,
  // weighted by Schlick's approximation of Fresnel's reflectance for an index of 1.5,
  // F = F0 + (1 - F0) (1 - cos)^5 with F0 = 0.04, adds F times the sky's radiance along it where
  // nothing in the scene is in the way (one occlusion ray a lane: what the mirror shows of the
  // scene itself is left dark), and the diffuse part keeps 1 - F. Returns the rays traced.
  uint64_t reflections(Packet* P) const {
    alignas(64) int rvalid[kPacket];
    alignas(64) RTCRay16 rr;
    float F[kPacket];
    int live = 0;
    for (int i = 0; i < kPacket; ++i) {
      rvalid[i] = 0;
      if (!P->valid[i] || !P->lit[i] || !P->smooth[i]) continue;
      const float dx = P->rh.ray.dir_x[i], dy = P->rh.ray.dir_y[i], dz = P->rh.ray.dir_z[i];
      const float nx = P->n[0][i], ny = P->n[1][i], nz = P->n[2][i];
      const float c = -(dx * nx + (dy * ny + dz * nz));  // the normal faces the camera: c >= 0
      if (!(c > 0.0f)) continue;
      const float rx = dx + 2.0f * c * nx, ry = dy + 2.0f * c * ny, rz = dz + 2.0f * c * nz;
      // Below the surface's own plane the mirror sees the surface: nothing to show.
      if (rx * P->ng[0][i] + (ry * P->ng[1][i] + rz * P->ng[2][i]) <= 0.0f) continue;
      const float m = 1.0f - c, m2 = m * m;
      F[i] = 0.04f + 0.96f * (m2 * m2 * m);
      rvalid[i] = -1;
      rr.dir_x[i] = rx;
      rr.dir_y[i] = ry;
      rr.dir_z[i] = rz;
      ++live;
    }
    if (!live) return 0;
    float* origin[3] = {rr.org_x, rr.org_y, rr.org_z};
    HWY_DYNAMIC_DISPATCH(ShadowOrigins)(*P, origin);
    for (int i = 0; i < kPacket; ++i) {
      rr.tnear[i] = 0.0f;
      rr.tfar[i] = rvalid[i] ? kInf : -kInf;
      rr.mask[i] = kMaskShadow;
      rr.flags[i] = 0;
      rr.time[i] = 0.0f;
      rr.id[i] = i;
    }
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // the mirror images of neighbouring pixels' rays
    rtcOccluded16(rvalid, bvh.handle(), &ctx, &rr);
    for (int i = 0; i < kPacket; ++i) {
      if (!rvalid[i]) continue;
      for (int c = 0; c < 3; ++c) P->albedo[c][i] *= 1.0f - F[i];
      if (rr.tfar[i] < 0.0f) continue;  // the scene is in the way
      const float rz = rr.dir_z[i];
      for (int c = 0; c < 3; ++c) {
        const float h = scene.sky_horizon[c], z = scene.sky_zenith[c];
        const float sky = rz < 0.0f ? 0.6f * h : h + std::sqrt(std::max(rz, 0.0f)) * (z - h);
        P->radiance[c][i] += F[i] * sky;
      }
    }
    return static_cast<uint64_t>(live);
  }

  // The ground a camera sees under an object (a car's floor above its sills, a pedestrian's body
  // between the legs) is not free space: the exact free space (freeSpaceRows) calls a point free
  // only when nothing stands on it below the clearance height, and the labels say the same, so
  // that their free space ends at the object's outline on the ground whatever the viewpoint (the
  // ground seen under a body reaches clearance * d / (H - clearance) past the outline from a camera
  // at height H and distance d, which biased the scans read from the labels). A lane whose surface
  // is drivable takes the class of the first surface a vertical ray meets above it, from kLift
  // above the hit (past markings and decals laid on the ground) up to the clearance; returns the
  // rays traced. Lanes where nothing stands in plan (GroundCover::mayCover(), most of an open lot's
  // ground) trace none, which changes no label (the rule costs 6.6 % of the lot's frame with the
  // grid, 8.5 % without it; docs/benchmarks.md).
  uint64_t footprints(float clearance, Packet* P) const {
    constexpr float kLift = GroundCover::kLift;
    alignas(64) int fvalid[kPacket];
    alignas(64) RTCRayHit16 up;
    int live = 0;
    for (int i = 0; i < kPacket; ++i) {
      fvalid[i] = 0;
      up.ray.tfar[i] = -kInf;
      up.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      up.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      if (!P->valid[i] || !P->lit[i] || !isFreeSpace(static_cast<SemanticClass>(P->label[i]))) continue;
      if (!cover.mayCover(P->p[0][i], P->p[1][i])) continue;
      up.ray.org_x[i] = P->p[0][i];
      up.ray.org_y[i] = P->p[1][i];
      up.ray.org_z[i] = P->p[2][i] + kLift;
      up.ray.dir_x[i] = 0.0f;
      up.ray.dir_y[i] = 0.0f;
      up.ray.dir_z[i] = 1.0f;
      up.ray.tnear[i] = 0.0f;
      up.ray.tfar[i] = clearance - kLift;
      up.ray.mask[i] = kMaskFreeSpace;
      up.ray.flags[i] = 0;
      up.ray.time[i] = 0.0f;
      up.ray.id[i] = i;
      fvalid[i] = -1;
      ++live;
    }
    if (!live) return 0;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // parallel rays from neighbouring points
    rtcIntersect16(fvalid, bvh.handle(), &ctx, &up);
    for (int i = 0; i < kPacket; ++i) {
      if (!fvalid[i] || up.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      const SemanticClass above = scene.meshes[up.hit.geomID[i]].semantic_class;
      if (standsOnGround(above)) P->label[i] = static_cast<uint8_t>(above);
    }
    return static_cast<uint64_t>(live);
  }

  // Radiance towards the camera: emission (or the sky) plus Lambertian reflection of the light.
  static void integrate(const Packet& P, bool lighting, float L[3][kPacket]) {
    if (!lighting) {
      for (int c = 0; c < 3; ++c)
        for (int i = 0; i < kPacket; ++i) L[c][i] = P.radiance[c][i] + (P.lit[i] ? P.albedo[c][i] : 0.0f);
      return;
    }
    // Four lanes at a time: a light a lane lacks or that is shadowed adds +0, which leaves E
    // (never -0) as it is.
    int max_lights = 0;
    for (int i = 0; i < kPacket; ++i) max_lights = std::max(max_lights, P.lights[i]);
    HWY_DYNAMIC_DISPATCH(IntegrateLights)(P, max_lights, L);
  }
};

Renderer::Renderer(const Scene& scene, const Rig& rig, const RenderOptions& options)
    : rig_(rig), options_(options) {
  VILIVO_CHECK(options.shadowed_lamps >= 0 && options.shadowed_lamps <= 8);
  FlushDenormals ftz;
  impl_ = std::make_unique<Impl>(scene, rig, options.lamp_radius, options.free_space_clearance, options.moving_meshes);
}

void Renderer::updateMovingMeshes() {
  impl_->bvh.update();
  impl_->cover.update();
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
  SensorModel sensor;  // the options' sensor at this frame's exposure
  int tiles_x = 0, tiles = 0;
  CameraImages* out = nullptr;
};

Renderer::CameraJob Renderer::cameraJob(size_t camera, const Eigen::Isometry3d& T_W_B,
                                        uint64_t frame_index, const CameraConditions& conditions,
                                        CameraImages* out) const {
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
  const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C * conditions.T_Ccal_C;
  job.R = T_W_C.linear().cast<float>();
  job.o = T_W_C.translation().cast<float>();
  job.theta_max = static_cast<float>(cam.model->maxTheta());
  job.noise_prefix = SensorModel::noisePrefix(options_.seed, frame_index, camera);
  job.sensor = options_.sensor;
  job.sensor.exposure *= conditions.exposure_gain;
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
  uint64_t n_primary = 0, n_shadow = 0, n_footprint = 0;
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
      n_shadow += impl.shadows(&P);
      n_shadow += impl.reflections(&P);
    }
    // The sensor, on the live lanes: their radiance moved down over the dead ones, in place.
    SensorModel::Pixels pixels;
    Impl::integrate(P, opt.lighting, pixels.radiance);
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
    job.sensor.exposePixels(theta_max, noise_prefix, &pixels);
  };
  for (int j = 4 * first; j != 4 * last; ++j) {
    const int tile = j / 4, sub = j % 4;
    const int tx = (tile % tiles_x) * kTileWidth, ty = (tile / tiles_x) * 4;
    Packet& P = packets[j & 1];
    const int active = Impl::generate(rays, R, tx + 4 * sub, ty, &P);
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
      n_footprint += impl.footprints(opt.free_space_clearance, &P);
    }
    if (pending) finish(*pending);
    pending = active > 0 ? &P : nullptr;
  }
  if (pending) finish(*pending);
  stats->primary_rays += n_primary;
  stats->shadow_rays += n_shadow;
  stats->footprint_rays += n_footprint;
}

CameraImages Renderer::renderCamera(size_t camera, const Eigen::Isometry3d& T_W_B,
                                    uint64_t frame_index, RenderStats* stats) const {
  CameraImages out;
  const CameraJob job = cameraJob(camera, T_W_B, frame_index, CameraConditions(), &out);
  std::atomic<uint64_t> primary{0}, shadow{0}, footprint{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, job.tiles), [&](const tbb::blocked_range<int>& r) {
    RenderStats s;
    renderTiles(job, r.begin(), r.end(), &s);
    primary += s.primary_rays;
    shadow += s.shadow_rays;
    footprint += s.footprint_rays;
  });
  if (stats) {
    stats->primary_rays += primary;
    stats->shadow_rays += shadow;
    stats->footprint_rays += footprint;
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

RenderedFrame Renderer::render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index,
                               const std::vector<CameraConditions>& cameras) const {
  return render(T_W_B, frame_index, nullptr, cameras);
}

// The four cameras' tiles and the free space's rows are one range of work items, so that both
// threads stay busy to the end of the frame rather than to the end of each camera.
RenderedFrame Renderer::render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index, RenderStats* stats,
                               const std::vector<CameraConditions>& cameras) const {
  VILIVO_CHECK(cameras.empty() || cameras.size() == rig_.cameras.size());
  RenderedFrame f;
  f.cameras.resize(rig_.cameras.size());
  std::vector<CameraJob> jobs;
  std::vector<int> first_item{0};  // of each camera, then of the free space
  for (size_t c = 0; c < rig_.cameras.size(); ++c) {
    jobs.push_back(cameraJob(c, T_W_B, frame_index, cameras.empty() ? CameraConditions() : cameras[c], &f.cameras[c]));
    first_item.push_back(first_item.back() + jobs.back().tiles);
  }
  if (options_.free_space) f.free_space = newFreeSpace();
  const int items = first_item.back() + f.free_space.rows;
  std::atomic<uint64_t> primary{0}, shadow{0}, footprint{0};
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
    footprint += s.footprint_rays;
  });
  if (stats) {
    stats->primary_rays += primary;
    stats->shadow_rays += shadow;
    stats->footprint_rays += footprint;
  }
  return f;
}

}  // namespace vilivo::sim
#endif  // HWY_ONCE
