// Renderer speed: frames/s for four cameras with labels (and the bird's-eye free space), Mrays/s,
// the OSMesa cross-check backend on the same scene and poses, and the BVH build time of 100k
// triangles. Run: build/sim/vilivo_sim_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <optional>

#include "sim/render/embree_scene.h"
#include "sim/scene/gltf_loader.h"
#include "sim/render/osmesa_renderer.h"
#include "sim/render/renderer.h"
#include "sim/scene/test_scenes.h"
#include "vilivo/core/rig.h"
#include "vilivo/core/se3.h"
#include "vilivo/core/simd.h"

namespace {

using namespace vilivo;

// Driving slowly along the test lot's lane, so that every frame differs.
Eigen::Isometry3d benchPose(uint64_t frame) {
  return makeIsometry(Eigen::Quaterniond(Eigen::AngleAxisd(0.002 * frame, Eigen::Vector3d::UnitZ())),
                      {-10.0 + 0.04 * frame, 0.0, 0.0});
}

void renderFrames(benchmark::State& state, const char* rig_path, const sim::Scene& scene) {
  const Rig rig = loadRig(rig_path);
  sim::RenderOptions opt;
  opt.sensor.exposure = 1.6f;
  const sim::Renderer renderer(scene, rig, opt);
  uint64_t frame = 0;
  sim::RenderStats stats;
  for (auto _ : state) {
    const Eigen::Isometry3d T_W_B = benchPose(frame);
    const sim::RenderedFrame f = renderer.render(T_W_B, frame, &stats);
    benchmark::DoNotOptimize(f.cameras[0].rgb.data);
    ++frame;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
  state.counters["Mrays/s"] = benchmark::Counter(
      static_cast<double>(stats.primary_rays + stats.shadow_rays + stats.footprint_rays) * 1e-6, benchmark::Counter::kIsRate);
  state.counters["shadow/primary"] =
      static_cast<double>(stats.shadow_rays) / static_cast<double>(std::max<uint64_t>(stats.primary_rays, 1));
}

void BM_Render640x400(benchmark::State& state) {
  renderFrames(state, "scenes/rigs/default-640x400.yaml", sim::test_scenes::parkingLot());
}
void BM_Render1280x800(benchmark::State& state) {
  renderFrames(state, "scenes/rigs/default.yaml", sim::test_scenes::parkingLot());
}
// The test lot with the kernels pinned to one SIMD target (vilivo/core/simd.h), as on a CPU that
// has no better one: the same bytes, the speed per target (docs/benchmarks.md).
void BM_Render640x400On(benchmark::State& state, const char* target) {
  bool supported = false;
  for (const SimdTarget& t : supportedSimdTargets()) supported |= t.name == target;
  if (!supported) {
    state.SkipWithError("this CPU or build lacks the target");
    return;
  }
  std::optional<ScopedSimdTarget> pinned;
  for (const SimdTarget& t : supportedSimdTargets())
    if (t.name == target) pinned.emplace(t);
  renderFrames(state, "scenes/rigs/default-640x400.yaml", sim::test_scenes::parkingLot());
}
// The committed indoor garage (35 ceiling lamps, two shadow rays a pixel), along its middle aisle.
void BM_RenderGarage640x400(benchmark::State& state) {
  renderFrames(state, "scenes/rigs/default-640x400.yaml", sim::loadGltfScene("scenes/indoor-garage.glb"));
}
// With repetitions, the fastest one too ("_min"): on a shared machine steal time only ever adds,
// so the minimum moves least between runs of the same binary.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
BENCHMARK(BM_Render640x400)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);
BENCHMARK(BM_Render1280x800)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);
#if defined(__x86_64__)
BENCHMARK_CAPTURE(BM_Render640x400On, avx3, "avx3")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);
BENCHMARK_CAPTURE(BM_Render640x400On, avx2, "avx2")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);
BENCHMARK_CAPTURE(BM_Render640x400On, sse4, "sse4")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);
#elif defined(__aarch64__)
BENCHMARK_CAPTURE(BM_Render640x400On, neon, "neon")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);
#endif
BENCHMARK_CAPTURE(BM_Render640x400On, scalar, "scalar")->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);
BENCHMARK(BM_RenderGarage640x400)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0)->ComputeStatistics("min", fastest);

// The OSMesa backend (frame_renderer.h) on the same scene and path: frames/s of render().
void renderOsMesaFrames(benchmark::State& state, const char* rig_path) {
  const Rig rig = loadRig(rig_path);
  const sim::Scene scene = sim::test_scenes::parkingLot();
  sim::RenderOptions opt;
  opt.sensor.exposure = 1.6f;
  const sim::OsMesaRenderer renderer(scene, rig, opt);
  uint64_t frame = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d T_W_B = benchPose(frame);
    sim::RenderedFrame f = renderer.render(T_W_B, frame);
    benchmark::DoNotOptimize(f.cameras[0].rgb.data);
    ++frame;
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frame), benchmark::Counter::kIsRate);
  state.counters["face_px"] = renderer.faceSize(0);
}
void BM_OsMesa640x400(benchmark::State& state) { renderOsMesaFrames(state, "scenes/rigs/default-640x400.yaml"); }
void BM_OsMesa1280x800(benchmark::State& state) { renderOsMesaFrames(state, "scenes/rigs/default.yaml"); }
BENCHMARK(BM_OsMesa640x400)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_OsMesa1280x800)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

void BM_BvhBuild100k(benchmark::State& state) {
  const sim::Scene scene = sim::test_scenes::parkingLot(224);  // 224^2 * 2 = 100k ground triangles
  for (auto _ : state) {
    const sim::EmbreeScene bvh(scene);
    benchmark::DoNotOptimize(bvh.handle());
  }
  state.counters["triangles"] = static_cast<double>(scene.triangleCount());
}
BENCHMARK(BM_BvhBuild100k)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

// main(): vilivo/core/bench_main.cc (VILIVO_SIMD_TARGET).
