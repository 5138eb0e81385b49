// Host-side build costs of the built-in scenes and their lights (Google Benchmark). The suite
// asserts what these produce; how long they take is measured here (docs/performance.md).
#include <benchmark/benchmark.h>

#include "scene/light_list.h"
#include "scene/loader.h"

namespace {

using namespace restir::scene;

// builtin:many-lights with state.range(0) emissive triangles (geometry, Morton sort, lights).
void BM_LoadManyLights(benchmark::State& state) {
  LoadOptions options;
  options.builtinLights = uint32_t(state.range(0));
  for (auto _ : state) {
    Scene scene = loadScene("builtin:many-lights", options);
    benchmark::DoNotOptimize(scene.emissiveTriangles.data());
  }
  state.counters["lights"] = double(state.range(0));
}
BENCHMARK(BM_LoadManyLights)->Arg(100000)->Arg(1000000)->Arg(3400000)->Unit(benchmark::kMillisecond);

// The light records and power alias table the GPU samples, from a loaded scene.
void BM_BuildLightList(benchmark::State& state) {
  LoadOptions options;
  options.builtinLights = uint32_t(state.range(0));
  const Scene scene = loadScene("builtin:many-lights", options);
  for (auto _ : state) {
    LightList lights = buildLightList(scene);
    benchmark::DoNotOptimize(lights.lights.data());
  }
}
BENCHMARK(BM_BuildLightList)->Arg(100000)->Arg(3400000)->Unit(benchmark::kMillisecond);

}  // namespace
