#include "sim/frame_renderer.h"

#include "sim/osmesa_renderer.h"
#include "sim/renderer.h"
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
  if (options.backend == RendererBackend::kOsMesa)
    return std::make_unique<OsMesaRenderer>(scene, rig, options);
  return std::make_unique<Renderer>(scene, rig, options);
}

}  // namespace vilivo::sim
