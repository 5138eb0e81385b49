// Soak (issue 14): thousands of frames at 32 x 18 of builtin:default (its sphere orbits) with
// the camera on the orbit path and every pass on: ReSTIR spatiotemporal reuse, indirect paths,
// SVGF and accumulation. Every 100th frame must be finite throughout, and the resident memory
// (VmRSS) may not grow between frame 100 and the end by more than kRssGrowthBoundKiB. Before
// the per-frame timing history was bounded it grew ~630 bytes a frame: ~1.8 MB over this run.
// The test prints its figures (docs/reliability.md quotes them).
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

constexpr uint32_t kFrames = 3000;
constexpr uint32_t kBaselineFrame = 100;  // allocations of the first frames (pipelines, caches) are done
constexpr long kRssGrowthBoundKiB = 512;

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

class Soak : public GpuTest {};

TEST_F(Soak, ThousandsOfMovingFramesWithEveryPassStayFiniteInConstantMemory) {
  const scene::Scene s = scene::loadScene("builtin:default");
  const scene::Camera base = s.cameras.empty() ? scene::framingCamera(s.bounds()) : s.cameras.front();
  const scene::CameraPath path = scene::CameraPath::orbit(base, s.bounds());
  render::RendererSettings settings;
  settings.width = 32;
  settings.height = 18;
  settings.jitter = true;
  settings.direct.mode = passes::DirectMode::Restir;
  settings.direct.reuse = passes::ReuseMode::Spatiotemporal;
  settings.indirect.enabled = true;
  settings.indirect.bounces = 3;
  settings.denoise.mode = passes::DenoiseMode::Svgf;
  settings.accumulate = true;
  render::Renderer renderer(ctx(), s, settings);

  long baseline = -1;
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
    if (f + 1 == kBaselineFrame) baseline = residentKiB();
  }
  const long end = residentKiB();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_GT(baseline, 0) << "cannot read VmRSS from /proc/self/status";
  std::printf("soak: %u frames (%zu checked finite) at 32x18 in %.1f s; VmRSS %ld KiB at frame %u, %ld KiB at the end "
              "(%+ld KiB, %.1f bytes a frame)\n",
              kFrames, checked, seconds, baseline, kBaselineFrame, end, end - baseline,
              double(end - baseline) * 1024.0 / double(kFrames - kBaselineFrame));
  EXPECT_LE(end - baseline, kRssGrowthBoundKiB);
  // The history kept every frame (the run is shorter than its bound).
  for (const PassTiming& pass : renderer.timings()) EXPECT_EQ(pass.milliseconds.size(), kFrames) << pass.name;
}

}  // namespace
}  // namespace restir::test
