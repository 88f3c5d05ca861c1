// Small scenes made in code, with known geometry, for the renderer's tests and benchmarks.
#pragma once

#include <Eigen/Core>

#include "sim/scene/scene.h"

namespace vilivo::sim::test_scenes {

// An axis-aligned box [lo, hi] (12 triangles, outward normals, flat shading), appended to scene.
void addBox(Scene* scene, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, SemanticClass c,
            int material, const std::string& name);
// A horizontal square grid of (cells x cells) quads at height z over [x0, x1] x [y0, y1], with
// texture coordinates repeating every `uv_period` metres.
void addGround(Scene* scene, float x0, float y0, float x1, float y1, float z, int cells,
               float uv_period, SemanticClass c, int material, const std::string& name);
// A texture of fine random grey grain (asphalt-like), deterministic in `seed`.
TextureImage grainTexture(int size, uint32_t seed, uint8_t mean, uint8_t amplitude);
// A checkerboard of `squares` x `squares` black and white squares.
TextureImage checkerTexture(int size, int squares);

// A sunny parking lot: 80 m x 80 m of textured asphalt finely triangulated (ground_cells^2 * 2
// triangles), rows of car-sized boxes, a wall. At least 20k triangles with the default.
Scene parkingLot(int ground_cells = 100);

}  // namespace vilivo::sim::test_scenes
