// The scene's triangles in an Embree 3 BVH, with what shading needs per triangle.
#pragma once

#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <vector>

#include "sim/scene/scene.h"

namespace vilivo::sim {

// Ray masks: which rays a geometry takes part in.
inline constexpr unsigned kMaskCamera = 1u;     // seen by the cameras: everything
inline constexpr unsigned kMaskShadow = 2u;     // casts shadows: all but emissive lamp bodies and sky
inline constexpr unsigned kMaskFreeSpace = 4u;  // stands on the ground: all but ceiling and sky

class EmbreeScene final {
 public:
  // Builds the BVH (high quality, robust traversal). The scene must outlive this object.
  // `moving`: meshes whose vertices change between frames (a scenario's actors); with any, the
  // scene is built for updates (Embree's dynamic scene, those meshes at refit quality).
  explicit EmbreeScene(const Scene& scene, const std::vector<size_t>& moving = {});
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene handle() const { return scene_; }
  // Takes the moving meshes' vertices from the scene again and rebuilds what they change.
  void update();
  const Scene& scene() const { return source_; }
  double buildMilliseconds() const { return build_ms_; }

  // Per mesh (geomID) and triangle (primID): the unit geometric normal, and the map from a
  // displacement on the triangle's plane to the change of its texture coordinates (2x3; zero
  // without texture coordinates).
  const Eigen::Vector3f& geometricNormal(unsigned geom, unsigned prim) const {
    return meshes_[geom].normal[prim];
  }
  const Eigen::Matrix<float, 2, 3>& dUvDp(unsigned geom, unsigned prim) const {
    return meshes_[geom].duv_dp[prim];
  }

 private:
  struct MeshData {
    std::vector<Eigen::Vector3f> normal;
    std::vector<Eigen::Matrix<float, 2, 3>> duv_dp;
  };

  void triangleData(size_t m);

  const Scene& source_;
  std::vector<size_t> moving_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  std::vector<MeshData> meshes_;
  double build_ms_ = 0.0;
};

}  // namespace vilivo::sim
