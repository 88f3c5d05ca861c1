// Loads a glTF 2.0 scene (.gltf with external or data-URI buffers and images, or .glb) into the
// renderer's Scene: world-space triangle meshes with semantic classes, materials, decoded
// textures and lights. docs/scene-format.md is the schema: what is read, the `extras` that give
// the semantic classes and the sky, the light units, and what is an error.
#pragma once

#include <string>

#include "sim/scene/scene.h"

namespace vilivo::sim {

// Throws vilivo::InputError naming the file and the node / mesh / material / image at fault for
// any malformed or unsupported input; never reads outside the file's buffers.
Scene loadGltfScene(const std::string& path);

}  // namespace vilivo::sim
