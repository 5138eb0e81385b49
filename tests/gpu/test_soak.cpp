// Soak (issue 14): 2000 frames at 32 x 18 of builtin:default (its sphere orbits) with the
// camera on the orbit path and every pass on: ReSTIR spatiotemporal reuse, indirect paths, SVGF
// and accumulation. Every 100th frame must be finite, and between frame 100 and the end
// - the heap in use (glibc's mallinfo2 over all arenas) may grow by at most kHeapGrowthBoundKiB:
//   the unbounded per-frame timing history grew it ~8 bytes per pass per frame (~150 KiB here);
// - the resident memory (VmRSS), measured after malloc_trim(0) returns the free pages the
//   allocator keeps, by at most kRssGrowthBoundKiB. Untrimmed, lavapipe's worker-thread arenas
//   grow ~0.5-0.9 KiB a frame with nothing more in use (docs/reliability.md).
// Its own context, without the validation layer (whose bookkeeping would be measured too, and
// which triples the run time); SyncValidation.* validates the same configuration.
// The test prints its figures (docs/reliability.md quotes them).
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "gpu_test_util.h"
#include "scene/camera_path.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

constexpr uint32_t kFrames = 2000;
constexpr uint32_t kBaselineFrame = 100;  // allocations of the first frames (pipelines, caches) are done
constexpr long kHeapGrowthBoundKiB = 64;
constexpr long kRssGrowthBoundKiB = 2048;  // ~1 KiB a frame: a leaked page a frame would be 7.6 MiB

// Bytes of heap in use (glibc, all arenas: small chunks and mmapped ones), excluding free
// chunks an arena keeps.
long heapInUseKiB() {
  const struct mallinfo2 info = mallinfo2();
  return long((info.uordblks + info.hblkhd) / 1024);
}

// VmRSS of this process in KiB (Linux /proc/self/status); -1 if unreadable.
long residentKiB() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmRSS:") {
      long kib = -1;
      status >> kib;
      return kib;
    }
    status.ignore(4096, '\n');
  }
  return -1;
}

// The first non-finite channel value of an image, as "x,y channel c", or "".
std::string firstNonFinite(const ImageF& image) {
  for (size_t i = 0; i < image.rgba.size(); ++i) {
    if (!std::isfinite(image.rgba[i])) {
      const size_t pixel = i / 4;
      return std::to_string(pixel % image.width) + "," + std::to_string(pixel / image.width) + " channel " +
             std::to_string(i % 4);
    }
  }
  return {};
}

TEST(Soak, ThousandsOfMovingFramesWithEveryPassStayFiniteInConstantMemory) {
  vk::Context context;
  const scene::Scene s = scene::loadScene("builtin:default");
  const scene::Camera base = s.cameras.empty() ? scene::framingCamera(s.bounds()) : s.cameras.front();
  const scene::CameraPath path = scene::CameraPath::orbit(base, s.bounds());
  render::RendererSettings settings;
  settings.width = 32;
  settings.height = 18;
  settings.jitter = true;
  settings.direct.mode = passes::DirectMode::Restir;
  settings.direct.reuse = passes::ReuseMode::Spatiotemporal;
  settings.indirect.mode = passes::IndirectMode::Path;
  settings.indirect.bounces = 3;
  settings.denoise.mode = passes::DenoiseMode::Svgf;
  settings.accumulate = true;
  render::Renderer renderer(context, s, settings);

  long baseline = -1, heapBaseline = -1;
  size_t checked = 0;
  const auto start = std::chrono::steady_clock::now();
  for (uint32_t f = 0; f < kFrames; ++f) {
    render::FrameInput in;
    in.frame = float(f);
    in.frameIndex = f;
    in.camera = path.at(base, float(f));
    in.prevCamera = f > 0 ? path.at(base, float(f) - 1.0f) : in.camera;
    renderer.render(in);
    if ((f + 1) % 100 == 0) {
      for (render::Aov aov : {render::Aov::Color, render::Aov::Indirect, render::Aov::Denoised}) {
        const std::string bad = firstNonFinite(renderer.readback(aov));
        ASSERT_EQ(bad, "") << "frame " << f << ": non-finite value at " << bad;
      }
      ++checked;
    }
    if (f + 1 == kBaselineFrame) {
      malloc_trim(0);
      baseline = residentKiB();
      heapBaseline = heapInUseKiB();
    }
  }
  const long untrimmedEnd = residentKiB();
  malloc_trim(0);
  const long end = residentKiB();
  const long heapEnd = heapInUseKiB();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_GT(baseline, 0) << "cannot read VmRSS from /proc/self/status";
  std::printf("soak: %u frames (%zu checked finite) at 32x18 in %.1f s (%.1f ms a frame)\n", kFrames, checked, seconds,
              seconds * 1000.0 / kFrames);
  std::printf("soak: heap in use %ld KiB at frame %u, %ld KiB at the end (%+ld KiB)\n", heapBaseline, kBaselineFrame,
              heapEnd, heapEnd - heapBaseline);
  std::printf("soak: VmRSS after malloc_trim %ld KiB at frame %u, %ld KiB at the end (%+ld KiB); untrimmed at the end "
              "%ld KiB (%+.0f bytes a frame)\n",
              baseline, kBaselineFrame, end, end - baseline, untrimmedEnd,
              double(untrimmedEnd - baseline) * 1024.0 / double(kFrames - kBaselineFrame));
  EXPECT_LE(heapEnd - heapBaseline, kHeapGrowthBoundKiB);
  EXPECT_LE(end - baseline, kRssGrowthBoundKiB);
  // The history kept every frame (the run is shorter than its bound).
  for (const PassTiming& pass : renderer.timings()) EXPECT_EQ(pass.milliseconds.size(), kFrames) << pass.name;
}

}  // namespace
}  // namespace restir::test
