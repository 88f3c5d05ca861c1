// Internal to vilivo_sim: the conversions between glTF numbers and Scene values that the loader
// and the SceneBuilder share, so that SceneBuilder::scene() equals, bit for bit, what
// loadGltfScene() returns for the file that SceneBuilder::write() makes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace vilivo::sim::gltf_convert {

// A glTF colour (a factor in [0, 1]) times a scalar (a light intensity, an emissive strength).
inline Eigen::Vector3f combineColour(const std::array<double, 3>& colour, double scale) {
  return Eigen::Vector3f(static_cast<float>(colour[0] * scale),
                         static_cast<float>(colour[1] * scale),
                         static_cast<float>(colour[2] * scale));
}

// A normal as the Scene stores it: unit length. One within 1e-6 of unit length is kept as it is,
// so that a unit normal reads back bit for bit. Returns false for a zero or non-finite normal.
inline bool unitNormal(const Eigen::Vector3d& n, Eigen::Vector3f* out) {
  const double len = n.norm();
  if (!(len > 1e-20) || !std::isfinite(len)) return false;
  if (std::abs(len - 1.0) <= 1e-6)
    *out = n.cast<float>();
  else
    *out = (n / len).cast<float>();
  return true;
}

// The inverse for writing: colour in [0, 1] with its largest component 1 (when scale > 0).
// `min_scale` 1 keeps factors already in [0, 1] unscaled (emissive without the extension).
inline void splitColour(const Eigen::Vector3f& value, double min_scale,
                        std::array<double, 3>* colour, double* scale) {
  double m = std::max({static_cast<double>(value.x()), static_cast<double>(value.y()),
                       static_cast<double>(value.z()), 0.0});
  *scale = std::max(m, min_scale);
  for (int i = 0; i < 3; ++i)
    (*colour)[static_cast<size_t>(i)] = *scale > 0 ? static_cast<double>(value[i]) / *scale : 0.0;
}

// The local transform of a glTF node from translation, rotation (x, y, z, w) and scale.
inline Eigen::Matrix4d trsMatrix(const Eigen::Vector3d& t, const Eigen::Quaterniond& q,
                                 const Eigen::Vector3d& s) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = q.toRotationMatrix() * s.asDiagonal();
  m.block<3, 1>(0, 3) = t;
  return m;
}

// KHR_lights_punctual: a directional light shines along the node's local -z.
// Returns false when the transform collapses the direction.
inline bool directionToLight(const Eigen::Matrix4d& world, Eigen::Vector3f* out) {
  Eigen::Vector3d d = -(world.block<3, 3>(0, 0) * Eigen::Vector3d(0, 0, -1));
  double n = d.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) return false;
  *out = (d / n).cast<float>();
  return true;
}

// The rotation that turns local +z into `direction_to_light` (unit).
inline Eigen::Quaterniond rotationForLight(const Eigen::Vector3f& direction_to_light) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0, 0, 1),
                                            direction_to_light.cast<double>().normalized())
      .normalized();
}

}  // namespace vilivo::sim::gltf_convert
