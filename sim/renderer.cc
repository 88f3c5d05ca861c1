#include "sim/renderer.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include "sim/embree_scene.h"
#include "sim/fisheye_rays.h"
#include "sim/texture.h"
#include "vilivo/core/bev_grid.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

constexpr int kPacket = 16;         // rays per Embree packet: a 4 x 4 block of pixels
constexpr int kTile = 8;            // pixels per side of a work item: four packets
constexpr float kInvPi = 0.318309886f;
constexpr float kPi = 3.14159265f;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Denormals make traversal slow; Embree wants them flushed in every tracing thread.
struct FlushDenormals {
  FlushDenormals() {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
};

// Lamps bucketed on a horizontal grid, so that a hit point finds the lamps near it quickly.
class LampGrid {
 public:
  LampGrid(const std::vector<PointLight>& lamps, float default_radius) : lamps_(lamps) {
    if (lamps.empty()) return;
    radius_.resize(lamps.size());
    float max_r = 0.0f;
    lo_ = Eigen::Vector2f::Constant(kInf);
    Eigen::Vector2f hi = Eigen::Vector2f::Constant(-kInf);
    for (size_t i = 0; i < lamps.size(); ++i) {
      radius_[i] = lamps[i].range > 0.0f ? lamps[i].range : default_radius;
      max_r = std::max(max_r, radius_[i]);
      lo_ = lo_.cwiseMin(lamps[i].position.head<2>());
      hi = hi.cwiseMax(lamps[i].position.head<2>());
    }
    cell_ = std::max(max_r, 1.0f);
    nx_ = static_cast<int>((hi.x() - lo_.x()) / cell_) + 1;
    ny_ = static_cast<int>((hi.y() - lo_.y()) / cell_) + 1;
    cells_.resize(static_cast<size_t>(nx_) * ny_);
    for (size_t i = 0; i < lamps.size(); ++i) {
      const int cx = static_cast<int>((lamps[i].position.x() - lo_.x()) / cell_);
      const int cy = static_cast<int>((lamps[i].position.y() - lo_.y()) / cell_);
      cells_[static_cast<size_t>(cy) * nx_ + cx].push_back(static_cast<int>(i));
    }
  }

  // Calls f(lamp index) for every lamp whose range covers p, in increasing index order per cell.
  template <typename F>
  void forEachNear(const Eigen::Vector3f& p, F&& f) const {
    if (lamps_.empty()) return;
    const int cx = static_cast<int>(std::floor((p.x() - lo_.x()) / cell_));
    const int cy = static_cast<int>(std::floor((p.y() - lo_.y()) / cell_));
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y)
      for (int x = std::max(cx - 1, 0); x <= std::min(cx + 1, nx_ - 1); ++x)
        for (int i : cells_[static_cast<size_t>(y) * nx_ + x])
          if ((lamps_[i].position - p).squaredNorm() < radius_[i] * radius_[i]) f(i);
  }

 private:
  const std::vector<PointLight>& lamps_;
  std::vector<float> radius_;
  std::vector<std::vector<int>> cells_;
  Eigen::Vector2f lo_ = Eigen::Vector2f::Zero();
  float cell_ = 1.0f;
  int nx_ = 0, ny_ = 0;
};

// What a primary ray found, before the shadow rays.
struct Shading {
  bool hit = false;
  SemanticClass label = SemanticClass::kSky;
  float range = 0.0f;
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  Eigen::Vector3f n = Eigen::Vector3f::Zero();   // shading normal, facing the camera
  Eigen::Vector3f ng = Eigen::Vector3f::Zero();  // geometric normal, facing the camera
  Eigen::Vector3f albedo = Eigen::Vector3f::Zero();
  Eigen::Vector3f radiance = Eigen::Vector3f::Zero();  // emission, and the sky for misses
  Eigen::Vector3f unshadowed = Eigen::Vector3f::Zero();  // lamp light without shadow rays
  // Light that reaches the point if the shadow ray to its source is free.
  std::array<Eigen::Vector3f, 1 + 8> light_irradiance;
  std::array<Eigen::Vector3f, 1 + 8> light_dir;  // unit, towards the light
  std::array<float, 1 + 8> light_dist;
  int lights = 0;
};

}  // namespace

struct Renderer::Impl {
  const Scene& scene;
  EmbreeScene bvh;
  std::vector<MipTexture> textures;
  std::vector<CameraRays> rays;
  LampGrid lamps;

  Impl(const Scene& s, const Rig& rig, float lamp_radius)
      : scene(s), bvh(s), lamps(s.lamps, lamp_radius) {
    textures.reserve(s.textures.size());
    for (const TextureImage& t : s.textures) textures.emplace_back(t);
    for (const RigCamera& c : rig.cameras) rays.emplace_back(*c.model);
  }

  Eigen::Vector3f skyRadiance(const Eigen::Vector3f& d) const {
    if (d.z() < 0.0f) return 0.6f * scene.sky_horizon;
    return scene.sky_horizon + std::sqrt(d.z()) * (scene.sky_zenith - scene.sky_horizon);
  }

  Eigen::Vector3f ambientIrradiance(const Eigen::Vector3f& n) const {
    const float up = 0.5f * (1.0f + n.z());
    return scene.ambient + kPi * (up * scene.sky_zenith + (1.0f - up) * 0.5f * scene.sky_horizon);
  }

  void shadeHit(const RTCRayHit16& rh, int lane, const Eigen::Vector3f& o, const Eigen::Vector3f& d,
                const Eigen::Vector3f& ddx, const Eigen::Vector3f& ddy, int shadowed_lamps,
                bool lighting, Shading* s) const {
    const unsigned geom = rh.hit.geomID[lane];
    if (geom == RTC_INVALID_GEOMETRY_ID) {
      s->radiance = skyRadiance(d);
      return;
    }
    const unsigned prim = rh.hit.primID[lane];
    const Mesh& mesh = scene.meshes[geom];
    s->hit = true;
    s->label = mesh.semantic_class;
    const float t = rh.ray.tfar[lane];
    s->range = t;
    s->p = o + t * d;
    if (mesh.semantic_class == SemanticClass::kSky) {
      s->radiance = skyRadiance(d);
      s->hit = false;  // no shading, no shadows
      return;
    }
    const float bu = rh.hit.u[lane], bv = rh.hit.v[lane], bw = 1.0f - bu - bv;
    const uint32_t i0 = mesh.indices[3 * prim], i1 = mesh.indices[3 * prim + 1],
                   i2 = mesh.indices[3 * prim + 2];
    Eigen::Vector3f ng = bvh.geometricNormal(geom, prim);
    if (ng.dot(d) > 0.0f) ng = -ng;
    Eigen::Vector3f n = ng;
    if (!mesh.normals.empty()) {
      n = (bw * mesh.normals[i0] + bu * mesh.normals[i1] + bv * mesh.normals[i2]);
      const float len = n.norm();
      n = len > 0.0f ? Eigen::Vector3f(n / len) : ng;
      if (n.dot(ng) < 0.0f) n = -n;
    }
    s->n = n;
    s->ng = ng;

    const Material* mat = mesh.material >= 0 ? &scene.materials[mesh.material] : nullptr;
    Eigen::Vector3f albedo = mat ? mat->base_colour : Eigen::Vector3f::Ones();
    if (mat && mat->base_colour_texture >= 0 && !mesh.uvs.empty()) {
      const Eigen::Vector2f uv = bw * mesh.uvs[i0] + bu * mesh.uvs[i1] + bv * mesh.uvs[i2];
      // The neighbouring pixels' rays meet the hit's tangent plane at p + dp; their texture
      // coordinates differ by duv_dp * dp.
      const float dn = d.dot(ng);
      Eigen::Vector2f duv_dx = Eigen::Vector2f::Zero(), duv_dy = Eigen::Vector2f::Zero();
      if (std::abs(dn) > 1e-6f) {
        const Eigen::Vector3f dpdx = t * (ddx - (ddx.dot(ng) / dn) * d);
        const Eigen::Vector3f dpdy = t * (ddy - (ddy.dot(ng) / dn) * d);
        const auto& M = bvh.dUvDp(geom, prim);
        duv_dx = M * dpdx;
        duv_dy = M * dpdy;
      } else {
        duv_dx = duv_dy = Eigen::Vector2f::Constant(kInf);
      }
      albedo = albedo.cwiseProduct(textures[mat->base_colour_texture].sample(
          uv, duv_dx, duv_dy, mat->wrap_s, mat->wrap_t));
    }
    s->albedo = albedo;
    if (mat) s->radiance = mat->emissive;
    s->lights = 0;
    if (!lighting) return;

    // The lights, each to be confirmed by a shadow ray.
    for (const DirectionalLight& sun : scene.suns) {
      if (s->lights >= 1) break;  // one sun
      const float c = n.dot(sun.direction_to_light);
      if (c <= 0.0f || ng.dot(sun.direction_to_light) <= 0.0f) continue;
      s->light_irradiance[s->lights] = c * sun.irradiance;
      s->light_dir[s->lights] = sun.direction_to_light;
      s->light_dist[s->lights] = kInf;
      ++s->lights;
    }
    const int first_lamp = s->lights;
    lamps.forEachNear(s->p, [&](int i) {
      const PointLight& L = scene.lamps[i];
      const Eigen::Vector3f to = L.position - s->p;
      const float d2 = to.squaredNorm();
      if (d2 < 1e-8f) return;
      const float dist = std::sqrt(d2);
      const Eigen::Vector3f l = to / dist;
      const float c = n.dot(l);
      if (c <= 0.0f || ng.dot(l) <= 0.0f) return;
      const Eigen::Vector3f e = (c / d2) * L.intensity;
      // Keep the strongest `shadowed_lamps` for shadow rays; the others light unshadowed.
      const int slots = first_lamp + shadowed_lamps;
      if (s->lights < slots) {
        s->light_irradiance[s->lights] = e;
        s->light_dir[s->lights] = l;
        s->light_dist[s->lights] = dist;
        ++s->lights;
        return;
      }
      int weakest = first_lamp;
      for (int k = first_lamp + 1; k < s->lights; ++k)
        if (s->light_irradiance[k].sum() < s->light_irradiance[weakest].sum()) weakest = k;
      if (e.sum() > s->light_irradiance[weakest].sum()) {
        s->unshadowed += s->light_irradiance[weakest];
        s->light_irradiance[weakest] = e;
        s->light_dir[weakest] = l;
        s->light_dist[weakest] = dist;
      } else {
        s->unshadowed += e;
      }
    });
  }
};

Renderer::Renderer(const Scene& scene, const Rig& rig, const RenderOptions& options)
    : rig_(rig), options_(options) {
  VILIVO_CHECK(options.shadowed_lamps >= 0 && options.shadowed_lamps <= 8);
  FlushDenormals ftz;
  impl_ = std::make_unique<Impl>(scene, rig, options.lamp_radius);
}

Renderer::~Renderer() = default;

double Renderer::bvhBuildMilliseconds() const { return impl_->bvh.buildMilliseconds(); }

CameraImages Renderer::renderCamera(size_t camera, const Eigen::Isometry3d& T_W_B,
                                    uint64_t frame_index, RenderStats* stats) const {
  const RigCamera& cam = rig_.cameras.at(camera);
  const CameraRays& rays = impl_->rays[camera];
  const int W = rays.width(), H = rays.height();
  CameraImages out;
  out.camera = cam.name;
  out.rgb = cv::Mat(H, W, CV_8UC3, cv::Scalar(0, 0, 0));
  out.label = cv::Mat(H, W, CV_8UC1, cv::Scalar(0));
  if (options_.depth) out.range_mm = cv::Mat(H, W, CV_16UC1, cv::Scalar(0));

  const Eigen::Isometry3d T_W_C = T_W_B * cam.T_B_C;
  const Eigen::Matrix3f R = T_W_C.linear().cast<float>();
  const Eigen::Vector3f o = T_W_C.translation().cast<float>();
  const float theta_max = static_cast<float>(cam.model->maxTheta());
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  std::atomic<uint64_t> primary{0}, shadow{0};
  const Impl& impl = *impl_;
  const RenderOptions& opt = options_;
  const uint64_t noise_prefix = SensorModel::noisePrefix(opt.seed, frame_index, camera);

  tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
    FlushDenormals ftz;
    uint64_t n_primary = 0, n_shadow = 0;
    RTCIntersectContext ctx;
    for (int tile = r.begin(); tile != r.end(); ++tile) {
      const int tx = (tile % tiles_x) * kTile, ty = (tile / tiles_x) * kTile;
      for (int sub = 0; sub < 4; ++sub) {
        const int bx = tx + (sub % 2) * 4, by = ty + (sub / 2) * 4;
        alignas(64) RTCRayHit16 rh;
        alignas(64) int valid[kPacket];
        int px[kPacket], py[kPacket];
        Eigen::Vector3f dir[kPacket];
        int active = 0;
        for (int i = 0; i < kPacket; ++i) {
          px[i] = bx + i % 4;
          py[i] = by + i / 4;
          valid[i] = 0;
          rh.ray.tnear[i] = 0.0f;
          rh.ray.tfar[i] = -kInf;  // inactive lanes
          rh.ray.mask[i] = kMaskCamera;
          rh.ray.flags[i] = 0;
          rh.ray.time[i] = 0.0f;
          rh.ray.id[i] = i;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
          if (px[i] >= W || py[i] >= H || !rays.valid(px[i], py[i])) continue;
          dir[i] = R * rays.bearing(px[i], py[i]);
          rh.ray.org_x[i] = o.x();
          rh.ray.org_y[i] = o.y();
          rh.ray.org_z[i] = o.z();
          rh.ray.dir_x[i] = dir[i].x();
          rh.ray.dir_y[i] = dir[i].y();
          rh.ray.dir_z[i] = dir[i].z();
          rh.ray.tfar[i] = kInf;
          valid[i] = -1;
          ++active;
        }
        if (active == 0) continue;
        n_primary += active;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcIntersect16(valid, impl.bvh.handle(), &ctx, &rh);

        Shading sh[kPacket];
        int max_lights = 0;
        for (int i = 0; i < kPacket; ++i) {
          if (!valid[i]) continue;
          impl.shadeHit(rh, i, o, dir[i], R * rays.dBearingDx(px[i], py[i]),
                        R * rays.dBearingDy(px[i], py[i]), opt.shadowed_lamps, opt.lighting, &sh[i]);
          max_lights = std::max(max_lights, sh[i].hit ? sh[i].lights : 0);
        }
        // One packet of shadow rays per light slot.
        bool visible[kPacket][1 + 8];
        for (int k = 0; k < max_lights; ++k) {
          alignas(64) RTCRay16 sr;
          alignas(64) int svalid[kPacket];
          int any = 0;
          for (int i = 0; i < kPacket; ++i) {
            svalid[i] = 0;
            sr.tnear[i] = 0.0f;
            sr.tfar[i] = -kInf;
            sr.mask[i] = kMaskShadow;
            sr.flags[i] = 0;
            sr.time[i] = 0.0f;
            sr.id[i] = i;
            visible[i][k] = false;
            if (!valid[i] || !sh[i].hit || k >= sh[i].lights) continue;
            const Eigen::Vector3f org = sh[i].p + (2e-3f * std::max(1.0f, sh[i].range * 1e-3f)) * sh[i].ng;
            sr.org_x[i] = org.x();
            sr.org_y[i] = org.y();
            sr.org_z[i] = org.z();
            sr.dir_x[i] = sh[i].light_dir[k].x();
            sr.dir_y[i] = sh[i].light_dir[k].y();
            sr.dir_z[i] = sh[i].light_dir[k].z();
            sr.tfar[i] = std::isinf(sh[i].light_dist[k]) ? kInf : sh[i].light_dist[k] - 1e-3f;
            svalid[i] = -1;
            ++any;
          }
          if (!any) continue;
          n_shadow += any;
          rtcInitIntersectContext(&ctx);
          rtcOccluded16(svalid, impl.bvh.handle(), &ctx, &sr);
          for (int i = 0; i < kPacket; ++i)
            if (svalid[i]) visible[i][k] = sr.tfar[i] >= 0.0f;
        }

        for (int i = 0; i < kPacket; ++i) {
          if (!valid[i]) continue;
          const int x = px[i], y = py[i];
          const Shading& s = sh[i];
          Eigen::Vector3f L = s.radiance;
          if (s.hit && !opt.lighting) {
            L += s.albedo;
          } else if (s.hit) {
            Eigen::Vector3f E = impl.ambientIrradiance(s.n) + s.unshadowed;
            for (int k = 0; k < s.lights; ++k)
              if (visible[i][k]) E += s.light_irradiance[k];
            L += kInvPi * s.albedo.cwiseProduct(E);
          }
          opt.sensor.exposePixel(L, rays.theta(x, y), theta_max, noise_prefix,
                                 static_cast<uint64_t>(y) * W + x, out.rgb.ptr<uint8_t>(y) + 3 * x);
          out.label.at<uint8_t>(y, x) = static_cast<uint8_t>(s.label);
          if (opt.depth && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID)
            out.range_mm.at<uint16_t>(y, x) = static_cast<uint16_t>(
                std::min(65535.0f, std::round(1000.0f * s.range)));
        }
      }
    }
    primary += n_primary;
    shadow += n_shadow;
  });
  if (stats) {
    stats->primary_rays += primary;
    stats->shadow_rays += shadow;
  }
  return out;
}

cv::Mat Renderer::freeSpace(const Eigen::Isometry3d& T_W_B) const {
  const VehicleParams& v = rig_.vehicle;
  const BevGrid grid(v.footprintCentre());
  const int N = grid.size();
  cv::Mat out(N, N, CV_8UC1, cv::Scalar(kBevOccupied));
  const float top = options_.free_space_clearance;
  const Impl& impl = *impl_;
  tbb::parallel_for(tbb::blocked_range<int>(0, N), [&](const tbb::blocked_range<int>& r) {
    FlushDenormals ftz;
    RTCIntersectContext ctx;
    for (int row = r.begin(); row != r.end(); ++row) {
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
          // A vertical ray down from the clearance height above the ground point.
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
  });
  return out;
}

RenderedFrame Renderer::render(const Eigen::Isometry3d& T_W_B, uint64_t frame_index) const {
  RenderedFrame f;
  for (size_t c = 0; c < rig_.cameras.size(); ++c)
    f.cameras.push_back(renderCamera(c, T_W_B, frame_index));
  if (options_.free_space) f.free_space = freeSpace(T_W_B);
  return f;
}

}  // namespace vilivo::sim
