// Final-visibility reuse (DirectLightingSettings::finalVisibilityReuse, shared/reservoir.h): shade
// skips its shadow ray where the final sample's visibility is already known. Where nothing moves
// the known visibility is exactly what the ray would find (same surface point, same light point),
// so the image must not change at all while most final shadow rays go; with the age limit at 0
// only this frame's initial ray is reused, which is exact even under motion.
#include <algorithm>
#include <cmath>

#include "gpu_test_util.h"
#include "scene/camera_path.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

constexpr uint32_t kW = 64, kH = 48;

struct FrameRun {
  ImageF direct;
  uint64_t shadeRays = 0;    // over the counted frames
};

// Frames 0..frames-1 of `s` (camera path `path` when given, the scene's animation time = frame
// index), counting rays over the last `counted` frames; returns the last frame's direct AOV.
FrameRun render(const scene::Scene& s, render::RendererSettings rs, bool reuse, uint32_t maxAge, uint32_t frames,
           uint32_t counted, const scene::CameraPath* path) {
  rs.width = kW;
  rs.height = kH;
  rs.indirect.mode = passes::IndirectMode::Off;
  rs.direct.finalVisibilityReuse = reuse;
  rs.direct.finalVisibilityMaxAge = maxAge;
  render::Renderer r(gpuContext(), s, rs);
  const scene::Camera base = s.cameras.at(0);
  FrameRun run;
  for (uint32_t f = 0; f < frames; ++f) {
    render::FrameInput in;
    in.camera = path ? path->at(base, float(f)) : base;
    in.prevCamera = path ? path->at(base, float(f == 0 ? 0 : f - 1)) : base;
    in.frame = float(f);
    in.frameIndex = f;
    r.setRayCounting(f + counted >= frames);
    r.render(in);
  }
  r.setRayCounting(false);
  const auto counts = r.takeRayCounts();
  run.shadeRays = counts.count("shade") ? counts.at("shade") : 0;
  run.direct = r.readback(render::Aov::Direct);
  return run;
}

double maxAbsDifference(const ImageF& a, const ImageF& b) {
  double worst = 0.0;
  for (size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, double(std::abs(a.rgba[i] - b.rgba[i])));
  return worst;
}

double maxValue(const ImageF& a) {
  double m = 0.0;
  for (float v : a.rgba) m = std::max(m, double(v));
  return m;
}

class FinalVisibility : public GpuTest {};

// builtin:small-lights (many small lights between occluders), still camera, default ReSTIR
// (spatiotemporal, biased): the same image to the bit with reuse on, and fewer final shadow
// rays. Where the final sample is the pixel's own (temporal output: its history's sample, aged,
// or this frame's initial pick), three frames in four reuse its visibility; where spatial reuse
// picked a neighbour's sample, shade traces, and next frame's history (the temporal output)
// does not hold that sample, so it learns nothing for it. With 5 neighbours weighing together as
// much as the pixel (neighborConfidence 0.2) that leaves 55 % of the rays here; 70 % is the bound.
TEST_F(FinalVisibility, StillSceneKeepsTheImageWithFewerShadowRays) {
  const scene::Scene s = scene::loadScene("builtin:small-lights");
  render::RendererSettings rs;
  const FrameRun off = render(s, rs, false, 3, 16, 8, nullptr);
  const FrameRun on = render(s, rs, true, 3, 16, 8, nullptr);
  ASSERT_TRUE(allFinite(on.direct));
  ASSERT_GT(maxValue(off.direct), 0.0);
  EXPECT_EQ(maxAbsDifference(on.direct, off.direct), 0.0);
  ASSERT_GT(off.shadeRays, 0u);
  EXPECT_LT(double(on.shadeRays), 0.7 * double(off.shadeRays)) << on.shadeRays << " of " << off.shadeRays;

  // Without reuse the final sample is the initial pick, whose ray shade would repeat: none is traced.
  render::RendererSettings noReuse = rs;
  noReuse.direct.reuse = passes::ReuseMode::None;
  const FrameRun risOff = render(s, noReuse, false, 3, 3, 2, nullptr);
  const FrameRun risOn = render(s, noReuse, true, 3, 3, 2, nullptr);
  ASSERT_GT(risOff.shadeRays, 0u);
  EXPECT_EQ(risOn.shadeRays, 0u);
  EXPECT_EQ(maxAbsDifference(risOn.direct, risOff.direct), 0.0);

  // Unbiased mode never reuses it: its estimate needs the final ray.
  rs.direct.bias = passes::BiasMode::Unbiased;
  const FrameRun unbiasedOff = render(s, rs, false, 3, 6, 3, nullptr);
  const FrameRun unbiasedOn = render(s, rs, true, 3, 6, 3, nullptr);
  EXPECT_EQ(unbiasedOn.shadeRays, unbiasedOff.shadeRays);
  EXPECT_EQ(maxAbsDifference(unbiasedOn.direct, unbiasedOff.direct), 0.0);
}

// builtin:default under an orbiting camera, with its orbiting sphere: with the age limit at 0
// shade reuses only this frame's initial visibility ray, taken from the same surface point to the
// same light point, so the image is unchanged although everything moves; some rays still go.
// With the default age limit the moving shadows make a difference (the approximation).
TEST_F(FinalVisibility, AgeZeroReusesOnlyThisFramesRayUnderMotion) {
  const scene::Scene s = scene::loadScene("builtin:default");
  const scene::CameraPath orbit = scene::CameraPath::orbit(s.cameras.at(0), s.bounds());
  render::RendererSettings rs;
  const FrameRun off = render(s, rs, false, 0, 10, 4, &orbit);
  const FrameRun age0 = render(s, rs, true, 0, 10, 4, &orbit);
  ASSERT_TRUE(allFinite(age0.direct));
  ASSERT_GT(maxValue(off.direct), 0.0);
  EXPECT_EQ(maxAbsDifference(age0.direct, off.direct), 0.0);
  EXPECT_LT(age0.shadeRays, off.shadeRays) << "the pixels that keep this frame's initial pick need no final ray";
  const FrameRun age3 = render(s, rs, true, 3, 10, 4, &orbit);
  ASSERT_TRUE(allFinite(age3.direct));
  EXPECT_LT(age3.shadeRays, age0.shadeRays);
}

}  // namespace
}  // namespace restir::test
