#include "sim/render/embree_scene.h"

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "vilivo/core/error.h"

namespace vilivo::sim {

namespace {

// Embree reports errors through the device; a failed build or a bad argument is a bug here, or
// memory exhaustion.
void checkDevice(RTCDevice device, const char* what) {
  const RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE)
    throw std::runtime_error(std::string("Embree error ") + std::to_string(static_cast<int>(e)) +
                             " in " + what);
}

}  // namespace

EmbreeScene::EmbreeScene(const Scene& scene, const std::vector<size_t>& moving) : source_(scene), moving_(moving) {
  const auto t0 = std::chrono::steady_clock::now();
  // VILIVO_EMBREE_CONFIG adds to Embree's device configuration, e.g. "isa=sse4.2" to pin its
  // kernels (whose hits differ in the last bits between ISAs; docs/simd.md).
  std::string config = "verbose=0";
  if (const char* extra = std::getenv("VILIVO_EMBREE_CONFIG"); extra && *extra) config += std::string(",") + extra;
  device_ = rtcNewDevice(config.c_str());
  if (!device_) throw std::runtime_error("Embree: cannot create a device");
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, moving_.empty() ? RTC_SCENE_FLAG_ROBUST
                                           : static_cast<RTCSceneFlags>(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_DYNAMIC));
  std::vector<bool> moves(scene.meshes.size(), false);
  for (size_t m : moving_) {
    VILIVO_CHECK(m < scene.meshes.size());
    moves[m] = true;
  }
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  meshes_.resize(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const Mesh& mesh = scene.meshes[m];
    const size_t tris = mesh.indices.size() / 3;
    if (tris == 0) continue;
    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) v[3 * i + c] = mesh.positions[i][c];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), tris));
    for (size_t i = 0; i < 3 * tris; ++i) idx[i] = mesh.indices[i];
    const bool emissive = mesh.material >= 0 && scene.materials[mesh.material].emissive.maxCoeff() > 0.0f;
    unsigned mask = kMaskCamera;
    if (!emissive && mesh.semantic_class != SemanticClass::kSky) mask |= kMaskShadow;
    if (isOnGround(mesh.semantic_class)) mask |= kMaskFreeSpace;
    rtcSetGeometryMask(geom, mask);
    if (moves[m]) rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_REFIT);
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(scene_, geom, static_cast<unsigned>(m));
    rtcReleaseGeometry(geom);
    checkDevice(device_, "geometry set-up");

    triangleData(m);
  }
  rtcCommitScene(scene_);
  checkDevice(device_, "BVH build");
  build_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The per-triangle normal and texture map of mesh m, from its vertices as the scene has them.
void EmbreeScene::triangleData(size_t m) {
  const Mesh& mesh = source_.meshes[m];
  const size_t tris = mesh.indices.size() / 3;
  MeshData& data = meshes_[m];
  data.normal.resize(tris);
  data.duv_dp.assign(tris, Eigen::Matrix<float, 2, 3>::Zero());
  for (size_t t = 0; t < tris; ++t) {
      const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
      const Eigen::Vector3f e1 = mesh.positions[i1] - mesh.positions[i0];
      const Eigen::Vector3f e2 = mesh.positions[i2] - mesh.positions[i0];
      const Eigen::Vector3f n = e1.cross(e2);
      data.normal[t] = n.norm() > 0.0f ? n.normalized() : Eigen::Vector3f::UnitZ();
      if (mesh.uvs.empty()) continue;
      // dP = a e1 + b e2 on the plane; [a b] = (E^T E)^-1 E^T dP; duv = [uv1-uv0 uv2-uv0] [a b].
      Eigen::Matrix<float, 3, 2> E;
      E << e1, e2;
      const Eigen::Matrix2f G = E.transpose() * E;
      if (std::abs(G.determinant()) < 1e-20f) continue;
      Eigen::Matrix2f UV;
      UV << mesh.uvs[i1] - mesh.uvs[i0], mesh.uvs[i2] - mesh.uvs[i0];
      data.duv_dp[t] = UV * G.inverse() * E.transpose();
  }
}

void EmbreeScene::update() {
  if (moving_.empty()) return;
  for (size_t m : moving_) {
    const Mesh& mesh = source_.meshes[m];
    if (mesh.indices.empty()) continue;
    RTCGeometry geom = rtcGetGeometry(scene_, static_cast<unsigned>(m));
    auto* v = static_cast<float*>(rtcGetGeometryBufferData(geom, RTC_BUFFER_TYPE_VERTEX, 0));
    for (size_t i = 0; i < mesh.positions.size(); ++i)
      for (int c = 0; c < 3; ++c) v[3 * i + c] = mesh.positions[i][c];
    rtcUpdateGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(geom);
    triangleData(m);
  }
  rtcCommitScene(scene_);
  checkDevice(device_, "BVH update");
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

}  // namespace vilivo::sim
