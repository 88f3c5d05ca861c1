#include "sim/render/frame_renderer.h"

#include <cmath>
#include <string>

#include "sim/render/osmesa_renderer.h"
#include "sim/render/renderer.h"
#include "vilivo/core/error.h"

namespace vilivo::sim {

RendererBackend parseRendererBackend(const std::string& name, const std::string& where) {
  if (name == "embree") return RendererBackend::kEmbree;
  if (name == "osmesa") return RendererBackend::kOsMesa;
  throw InputError(where, "renderer", "embree or osmesa", "'" + name + "'");
}

std::string rendererBackendName(RendererBackend backend) {
  return backend == RendererBackend::kOsMesa ? "osmesa" : "embree";
}

std::unique_ptr<FrameRenderer> makeRenderer(const Scene& scene, const Rig& rig,
                                            const RenderOptions& options) {
  if (options.backend == RendererBackend::kOsMesa) {
    if (!options.moving_meshes.empty())
      throw InputError("", "--renderer", "embree for a scenario with moving actors (osmesa draws static scenes)",
                       "osmesa");
    return std::make_unique<OsMesaRenderer>(scene, rig, options);
  }
  return std::make_unique<Renderer>(scene, rig, options);
}

Rig rigAtResolution(const Rig& rig, int width, int height, const std::string& where) {
  if (width <= 0 && height <= 0) return rig;
  const int w0 = rig.cameras.front().model->width(), h0 = rig.cameras.front().model->height();
  for (const RigCamera& c : rig.cameras)
    if (c.model->width() != w0 || c.model->height() != h0)
      throw InputError(where, "--resolution", "a rig whose cameras share one resolution");
  const double s = static_cast<double>(width) / w0;
  if (std::abs(h0 * s - height) > 0.5 + 1e-9)
    throw InputError(where, "--resolution",
                     "the rig's aspect ratio (" + std::to_string(w0) + "x" + std::to_string(h0) + " scaled)",
                     std::to_string(width) + "x" + std::to_string(height));
  return rig.scaled(s);
}

}  // namespace vilivo::sim
