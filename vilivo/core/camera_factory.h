// Builds a camera model from its name and named intrinsics, as rig files and importers hold them.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vilivo/core/camera_model.h"

namespace vilivo {

// The model names makeCameraModel() accepts.
const std::vector<std::string>& cameraModelNames();
// The intrinsics a model needs, in order.
std::vector<std::string> cameraParamNames(const std::string& model);

// Throws InputError(where, field_prefix + "...") for an unknown model, a missing or unknown
// intrinsic, or a model that fails CameraModel::validate() (non-finite values, a lens mapping that
// is not monotonic over the field of view).
std::unique_ptr<CameraModel> makeCameraModel(const std::string& model, int width, int height,
                                             double fov_deg,
                                             const std::map<std::string, double>& intrinsics,
                                             const std::string& where,
                                             const std::string& field_prefix);

}  // namespace vilivo
