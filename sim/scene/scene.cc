#include "sim/scene/scene.h"

#include <limits>

namespace vilivo::sim {

size_t Scene::triangleCount() const {
  size_t n = 0;
  for (const Mesh& m : meshes) n += m.indices.size() / 3;
  return n;
}

void Scene::bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const {
  *lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  *hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  for (const Mesh& m : meshes)
    for (const Eigen::Vector3f& p : m.positions) {
      *lo = lo->cwiseMin(p);
      *hi = hi->cwiseMax(p);
    }
}

}  // namespace vilivo::sim
