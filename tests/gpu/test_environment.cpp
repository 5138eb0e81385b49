// HDR environment maps on the GPU (docs/environment.md): a constant map equals the constant
// environment, the sun-disc closed form on a Lambert plane in reference mode and in ReSTIR,
// rotation, the hidden background, and bad map files on the command line. Test maps come from
// tests/common/environment_test_maps.h; tolerances come from the spread of independent batches
// (4 standard errors of their mean, plus 0.2 % for float sums).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "app/options.h"
#include "app/scene_setup.h"
#include "common/environment_test_maps.h"
#include "common/run_command.h"
#include "common/test_stats.h"
#include "core/metrics.h"
#include "gpu_test_util.h"
#include "scene/environment_map.h"

namespace restir::test {
namespace {

using render::Aov;

constexpr double kPiD = 3.14159265358979323846;
constexpr float kRho = 0.5f;     // the plane's albedo (Lambert lobe only)
constexpr uint32_t kSize = 32;   // image side (px)

std::filesystem::path tempDir() {
  auto dir = std::filesystem::temp_directory_path() / ("restir_envgpu_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::shared_ptr<scene::EnvironmentMap> makeMap(uint32_t width, uint32_t height, std::vector<glm::vec3> texels,
                                               float rotationDegrees = 0.0f) {
  auto map = std::make_shared<scene::EnvironmentMap>(width, height, std::move(texels), "test map");
  map->setRotationDegrees(rotationDegrees);
  return map;
}

// A 40 m Lambert square of albedo kRho facing `normal` (+Y or -X), nothing else: it sees the
// environment over its whole hemisphere and never itself, so one reflection is all there is.
scene::Scene planeFacing(glm::vec3 normal) {
  TestScene t;
  const scene::Material m = makeMaterial({kRho, kRho, kRho, 1.0f}, 1.0f, 0.0f);
  if (normal.y > 0.5f) {
    t.addQuad({0, 0, 0}, {20, 0, 0}, {0, 0, 20}, m);  // cross(halfV, halfU) = +Y
  } else {
    t.addQuad({0, 0, 0}, {0, 20, 0}, {0, 0, 20}, m);  // cross(halfV, halfU) = -X
  }
  return t.scene;
}

// Looking straight down at the +Y plane, or along +X at the -X plane, filling the image.
scene::Camera cameraFor(glm::vec3 normal) {
  if (normal.y > 0.5f) return lookAt({0, 4, 0}, {0, 0, 0}, glm::radians(30.0f), {0, 0, -1});
  return lookAt({-4, 0, 0}, {0, 0, 0}, glm::radians(30.0f));
}

render::RendererSettings baseSettings() {
  render::RendererSettings rs;
  rs.width = rs.height = kSize;
  rs.direct.lambertOnly = true;
  rs.indirect.bounces = 2;
  return rs;
}

// Reference mode: `batches` successive batches of `spp` samples per pixel on one renderer (each
// batch's samples have their own random streams); the image mean of each batch, recovered from
// the running means, is an independent estimate.
MeanSe referenceMean(const scene::Scene& s, const scene::Camera& cam, uint32_t spp, uint32_t batches) {
  render::RendererSettings rs = baseSettings();
  rs.mode = render::RenderMode::Reference;
  render::Renderer r(gpuContext(), s, rs);
  render::FrameInput in;
  in.camera = in.prevCamera = cam;
  std::vector<double> means;
  double previous = 0.0;
  for (uint32_t b = 0; b < batches; ++b) {
    r.renderReference(in, spp);
    const ImageF c = r.readback(Aov::Color);
    EXPECT_TRUE(allFinite(c));
    const double running = imageMean(c);
    means.push_back(double(b + 1) * running - double(b) * previous);
    previous = running;
  }
  return meanSe(means);
}

// Real time with `rs` (no temporal reuse, no accumulation: frames are independent): the image
// means of `frames` frames.
MeanSe realtimeMean(const scene::Scene& s, const scene::Camera& cam, const render::RendererSettings& rs,
                    uint32_t frames) {
  render::Renderer r(gpuContext(), s, rs);
  render::FrameInput in;
  in.camera = in.prevCamera = cam;
  std::vector<double> means;
  for (uint32_t f = 0; f < frames; ++f) {
    in.frameIndex = f;
    r.render(in);
    const ImageF c = r.readback(Aov::Color);
    EXPECT_TRUE(allFinite(c));
    means.push_back(imageMean(c));
  }
  return meanSe(means);
}

// ReSTIR with spatial reuse (unbiased: pairwise MIS with visibility), 8 candidates per pixel.
// Temporal reuse would correlate the frames whose spread gives the tolerance; the spatial pass
// re-evaluates neighbours' environment samples exactly as the temporal one does.
render::RendererSettings restirSettings() {
  render::RendererSettings rs = baseSettings();
  rs.direct.mode = passes::DirectMode::Restir;
  rs.direct.reuse = passes::ReuseMode::Spatial;
  rs.direct.bias = passes::BiasMode::Unbiased;
  rs.direct.candidates = 8;
  return rs;
}

class EnvironmentGpu : public GpuTest {};

// ---- A constant map is the constant environment ---------------------------------------------

// A 16 x 8 map file (.exr, float32) of constant L and --environment L (a 1x1 map on the GPU)
// both give the plane rho L (reference mode and ReSTIR, each within 4 standard errors of the
// batch means plus 0.2 %), and the background seen directly is L where both look the map up
// (the filtered constant, to float rounding).
TEST_F(EnvironmentGpu, ConstantMapEqualsConstantEnvironment) {
  const float L = 1.5f;
  const double expected = double(kRho) * L;
  const glm::vec3 up(0, 1, 0);
  scene::Scene constant = planeFacing(up);
  constant.environment = glm::vec3(L);
  scene::Scene mapped = planeFacing(up);
  const std::string file = (tempDir() / "constant.exr").string();
  writeExrFile(file, 16, 8, std::vector<glm::vec3>(16 * 8, glm::vec3(L)));
  mapped.environmentMap = std::make_shared<scene::EnvironmentMap>(scene::loadEnvironmentMap(file));
  const scene::Camera cam = cameraFor(up);
  for (const scene::Scene* s : {&constant, &mapped}) {
    const char* name = s == &constant ? "constant" : "16x8 map file";
    const MeanSe ref = referenceMean(*s, cam, 4, 8);
    const MeanSe rt = realtimeMean(*s, cam, restirSettings(), 8);
    std::cout << fmt::format("{}: reference {:.5f} +- {:.5f}, restir {:.5f} +- {:.5f} (expected {:.5f})\n", name,
                             ref.mean, ref.se, rt.mean, rt.se, expected);
    EXPECT_NEAR(ref.mean, expected, 4.0 * ref.se + 2e-3 * expected) << name;
    EXPECT_NEAR(rt.mean, expected, 4.0 * rt.se + 2e-3 * expected) << name;
  }
  // The background: a camera looking up into the sky.
  const scene::Camera sky = lookAt({0, 4, 0}, {0, 8, 0}, glm::radians(30.0f), {0, 0, -1});
  for (const scene::Scene* s : {&constant, &mapped}) {
    render::RendererSettings rs = baseSettings();
    render::Renderer r(gpuContext(), *s, rs);
    render::FrameInput in;
    in.camera = in.prevCamera = sky;
    r.render(in);
    EXPECT_NEAR(imageMean(r.readback(Aov::Color)), L, 1e-5 * L);
    rs.mode = render::RenderMode::Reference;
    render::Renderer ref(gpuContext(), *s, rs);
    ref.renderReference(in, 2);
    EXPECT_NEAR(imageMean(ref.readback(Aov::Color)), L, 1e-5 * L);
  }
}

// ---- The sun disc: E = pi L_sky + E_sun ------------------------------------------------------

// docs/environment.md, "Closed form for the GPU test": a constant sky L_sky plus a disc of
// half-angle a = n pi / height at the zenith adding L_s, over a Lambert plane facing +Y, reflects
// rho (L_sky + E_sun / pi), E_sun = L_s pi sin^2(a), plus the bilinear ramp of the disc's edge,
// pi L_s h^2 cos(2a) / 12 in E (h = pi / height). The disc covers 2 % of the hemisphere but
// brings 3/4 of the irradiance: what importance sampling by the map's table is for.
struct SunDisc {
  uint32_t width = 128, height = 64, rows = 4;
  float sky = 0.5f, sun = 40.0f;
  double a() const { return double(rows) * kPiD / double(height); }
  double expected() const {
    const double h = kPiD / double(height);
    const double eSun = double(sun) * kPiD * std::sin(a()) * std::sin(a());
    const double ramp = kPiD * double(sun) * h * h * std::cos(2.0 * a()) / 12.0;
    return double(kRho) * (double(sky) + (eSun + ramp) / kPiD);
  }
  std::vector<glm::vec3> texels() const {
    return zenithDiscMap(width, height, glm::vec3(sky), glm::vec3(sun), rows);
  }
};

TEST_F(EnvironmentGpu, SunDiscOverLambertPlaneInReferenceMode) {
  const SunDisc d;
  scene::Scene s = planeFacing({0, 1, 0});
  s.environmentMap = makeMap(d.width, d.height, d.texels());
  const MeanSe m = referenceMean(s, cameraFor({0, 1, 0}), 8, 8);
  std::cout << fmt::format("sun disc, reference: {:.5f} +- {:.5f} (expected {:.5f}, sky alone {:.5f})\n", m.mean, m.se,
                           d.expected(), double(kRho) * d.sky);
  EXPECT_NEAR(m.mean, d.expected(), 4.0 * m.se + 2e-3 * d.expected());
  EXPECT_LT(m.se, 1e-2 * d.expected()) << "importance sampling should make 8 spp of this map nearly noise-free";
}

TEST_F(EnvironmentGpu, SunDiscOverLambertPlaneInRestir) {
  const SunDisc d;
  scene::Scene s = planeFacing({0, 1, 0});
  s.environmentMap = makeMap(d.width, d.height, d.texels());
  const MeanSe m = realtimeMean(s, cameraFor({0, 1, 0}), restirSettings(), 8);
  std::cout << fmt::format("sun disc, restir: {:.5f} +- {:.5f} (expected {:.5f})\n", m.mean, m.se, d.expected());
  EXPECT_NEAR(m.mean, d.expected(), 4.0 * m.se + 2e-3 * d.expected());
}

// --environment-sampling uniform draws directions uniformly over the sphere (density 1 / (4 pi))
// from the same map: the same expected value, far more noise with the sun at 2 % of the
// hemisphere (the standard error of 8 batches at least twice the importance-sampled one).
TEST_F(EnvironmentGpu, SunDiscWithUniformSamplingIsUnbiasedButNoisier) {
  const SunDisc d;
  scene::Scene s = planeFacing({0, 1, 0});
  s.environmentMap = makeMap(d.width, d.height, d.texels());
  const MeanSe importance = referenceMean(s, cameraFor({0, 1, 0}), 8, 8);
  s.environmentSampling = scene::EnvironmentSampling::Uniform;
  const MeanSe uniform = referenceMean(s, cameraFor({0, 1, 0}), 8, 8);
  std::cout << fmt::format("sun disc, reference, uniform sampling: {:.5f} +- {:.5f}; importance {:.5f} +- {:.5f} "
                           "(expected {:.5f})\n",
                           uniform.mean, uniform.se, importance.mean, importance.se, d.expected());
  EXPECT_NEAR(uniform.mean, d.expected(), 4.0 * uniform.se + 2e-3 * d.expected());
  EXPECT_GT(uniform.se, 2.0 * importance.se);
}

// ---- Rotation ----------------------------------------------------------------------------------

// A sun on the horizon in the map's centre column (map direction -Z) over a constant sky, and a
// plane facing -X. docs/environment.md: at rotation +90 degrees the centre column looks along -X,
// so the plane faces the sun; at -90 it looks along +X, behind the plane, which then sees the sky
// alone (rho L_sky exactly up to noise); at 0 the sun is on the plane's horizon.
TEST_F(EnvironmentGpu, RotationTurnsTheSunAsDocumented) {
  SkyWithSun f;
  f.zenith = f.horizon = f.ground = glm::vec3(0.5f);
  f.sunDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  f.sunAngularRadius = 0.15f;
  f.sunRadiance = glm::vec3(20.0f);
  const uint32_t w = 128, h = 64;
  const std::vector<glm::vec3> texels = rasterizeMap(w, h, f);
  const double sky = double(kRho) * 0.5;
  const double sun = double(kRho) * 20.0 * std::sin(0.15) * std::sin(0.15);  // rho E_sun / pi, disc on the normal
  const glm::vec3 normal(-1, 0, 0);
  std::vector<double> means;
  for (float degrees : {90.0f, -90.0f, 0.0f}) {
    scene::Scene s = planeFacing(normal);
    s.environmentMap = makeMap(w, h, texels, degrees);
    // The CPU map agrees on where the sun went.
    const glm::vec3 towardsSun = s.environmentMap->radiance(glm::vec3(-1, 0, 0));
    EXPECT_EQ(towardsSun.x > 10.0f, degrees == 90.0f) << degrees;
    const MeanSe m = referenceMean(s, cameraFor(normal), 4, 8);
    std::cout << fmt::format("rotation {}: {:.5f} +- {:.5f} (sky alone {:.5f}, sky + sun {:.5f})\n", degrees, m.mean,
                             m.se, sky, sky + sun);
    means.push_back(m.mean);
    if (degrees == -90.0f) {
      EXPECT_NEAR(m.mean, sky, 4.0 * m.se + 2e-3 * sky);
    }
    // The rasterised disc is not exactly round, and the filter ramps its edge: 5 % of the sun's part.
    if (degrees == 90.0f) {
      EXPECT_NEAR(m.mean, sky + sun, 4.0 * m.se + 0.05 * sun);
    }
  }
  // At 0 degrees the sun straddles the plane's horizon: under a quarter of what facing it gives.
  EXPECT_LT(means[2], means[1] + 0.25 * (means[0] - means[1]));
}

// ---- --environment-visible off -------------------------------------------------------------

// Hiding the background blackens the pixels that see the map and changes nothing else: the same
// seed renders the plane identically, and a view of the sky alone is black (real time and
// reference mode).
TEST_F(EnvironmentGpu, HiddenBackgroundIsBlackAndLightsTheSame) {
  const SunDisc d;
  scene::Scene shown = planeFacing({0, 1, 0});
  shown.environmentMap = makeMap(d.width, d.height, d.texels());
  scene::Scene hidden = shown;
  hidden.environmentVisible = false;
  // Half plane, half sky: looking at the horizon.
  const scene::Camera horizon = lookAt({0, 1, 0}, {0, 1, -10}, glm::radians(60.0f));
  for (render::RenderMode mode : {render::RenderMode::Realtime, render::RenderMode::Reference}) {
    render::RendererSettings rs = baseSettings();
    rs.mode = mode;
    render::FrameInput in;
    in.camera = in.prevCamera = horizon;
    render::Renderer a(gpuContext(), shown, rs), b(gpuContext(), hidden, rs);
    if (mode == render::RenderMode::Reference) {
      a.renderReference(in, 2);
      b.renderReference(in, 2);
    } else {
      a.render(in);
      b.render(in);
    }
    const ImageF ia = a.readback(Aov::Color), ib = b.readback(Aov::Color);
    uint32_t sky = 0, plane = 0;
    for (uint32_t y = 0; y < kSize; ++y) {
      for (uint32_t x = 0; x < kSize; ++x) {
        const float* pa = ia.at(x, y);
        const float* pb = ib.at(x, y);
        if (y < kSize / 2 - 1) {  // above the horizon: the sky
          ++sky;
          EXPECT_GT(rgbMean(pa), 0.9 * d.sky) << x << "," << y;
          EXPECT_EQ(rgbMean(pb), 0.0) << x << "," << y;
        } else if (y > kSize / 2 + 3) {  // below, nearer than the plane's edge: lit the same
          ++plane;
          EXPECT_EQ(pa[0], pb[0]) << x << "," << y;
          EXPECT_EQ(pa[1], pb[1]) << x << "," << y;
          EXPECT_EQ(pa[2], pb[2]) << x << "," << y;
          EXPECT_GT(rgbMean(pb), 0.0);
        }
      }
    }
    EXPECT_GT(sky, 0u);
    EXPECT_GT(plane, 0u);
  }
}

// ---- Live rotation and intensity (Renderer::updateEnvironment) ---------------------------------

// A Lambert plane facing -X under the rotation test's horizon sun (over a sky and ground of
// different colours), and a point light in front of it: two lights, so the intensity also moves
// the power table's choice between them. `rotationDegrees` and `intensity` are the map's.
scene::Scene liveScene(float rotationDegrees, float intensity) {
  SkyWithSun f;
  f.sunDirection = glm::vec3(0.0f, 0.0f, -1.0f);
  f.sunAngularRadius = 0.15f;
  f.sunRadiance = glm::vec3(20.0f, 16.0f, 12.0f);
  scene::Scene s = planeFacing({-1, 0, 0});
  s.environmentMap = makeMap(128, 64, rasterizeMap(128, 64, f), rotationDegrees);
  s.environmentMap->setIntensity(intensity);
  scene::PunctualLight light;
  light.position = {-2.0f, 0.0f, 0.0f};
  light.intensity = 4.0f;  // cd: 1 W/m^2 on the plane straight below it
  s.punctualLights.push_back(light);
  return s;
}

// `frames` frames from frame index 0 (reference mode: batches of 2 spp), the last one's colour.
ImageF renderFrames(render::Renderer& r, const scene::Camera& cam, uint32_t frames, bool reference) {
  render::FrameInput in;
  in.camera = in.prevCamera = cam;
  for (uint32_t f = 0; f < frames; ++f) {
    in.frameIndex = f;
    if (reference) {
      r.renderReference(in, 2);
    } else {
      r.render(in);
    }
  }
  return r.readback(Aov::Color);
}

// Turning and scaling the map of a running renderer, which has temporal history (ReSTIR's
// spatiotemporal reuse, indirect paths, accumulation; or a reference's running sum), gives
// exactly the frames a new renderer built with the new values renders: the environment's GPU
// description, its light record and the power table are rewritten, and every pass's history is
// dropped. The change itself is large (the sun turns onto the plane, 2.5 times as bright).
TEST_F(EnvironmentGpu, LiveRotationAndIntensityRenderWhatANewRendererRenders) {
  const scene::Camera cam = cameraFor({-1, 0, 0});
  for (bool reference : {false, true}) {
    render::RendererSettings rs = restirSettings();
    rs.direct.reuse = passes::ReuseMode::Spatiotemporal;
    rs.accumulate = true;
    if (reference) rs.mode = render::RenderMode::Reference;
    scene::Scene live = liveScene(0.0f, 1.0f);
    render::Renderer r(gpuContext(), live, rs);
    const ImageF before = renderFrames(r, cam, 3, reference);
    live.environmentMap->setRotationDegrees(90.0f);
    live.environmentMap->setIntensity(2.5f);
    ASSERT_TRUE(r.updateEnvironment());
    const ImageF after = renderFrames(r, cam, 3, reference);

    const scene::Scene freshScene = liveScene(90.0f, 2.5f);
    render::Renderer fresh(gpuContext(), freshScene, rs);
    const ImageF expected = renderFrames(fresh, cam, 3, reference);
    const char* mode = reference ? "reference" : "restir";
    EXPECT_TRUE(allFinite(after)) << mode;
    EXPECT_EQ(after.rgba, expected.rgba) << mode << ": the live change differs from a new renderer";
    std::cout << fmt::format("{}: mean {:.4f} before, {:.4f} after the live change, {:.4f} new renderer\n", mode,
                             imageMean(before), imageMean(after), imageMean(expected));
    EXPECT_GT(imageMean(after), 2.0 * imageMean(before)) << mode;
  }
}

// The constant form (--environment L times --environment-intensity, a 1x1 map on the GPU) changes
// live too: its one texel is uploaded again.
TEST_F(EnvironmentGpu, LiveIntensityOfAConstantEnvironment) {
  const scene::Camera cam = cameraFor({-1, 0, 0});
  render::RendererSettings rs = baseSettings();
  rs.mode = render::RenderMode::Reference;
  scene::Scene live = liveScene(0.0f, 1.0f);
  live.environmentMap.reset();
  live.environment = glm::vec3(0.5f, 0.6f, 0.7f);
  render::Renderer r(gpuContext(), live, rs);
  const ImageF before = renderFrames(r, cam, 2, true);
  live.environment = glm::vec3(0.5f, 0.6f, 0.7f) * 3.0f;
  ASSERT_TRUE(r.updateEnvironment());
  const ImageF after = renderFrames(r, cam, 2, true);
  const scene::Scene freshScene = live;
  render::Renderer fresh(gpuContext(), freshScene, rs);
  EXPECT_EQ(after.rgba, renderFrames(fresh, cam, 2, true).rgba);
  EXPECT_GT(imageMean(after), 1.5 * imageMean(before));
}

// An intensity to or from 0 adds or removes the environment's light (the light list changes
// length), and another map brings other tables: updateEnvironment refuses, and the renderer
// keeps rendering what it had.
TEST_F(EnvironmentGpu, LiveUpdateRefusesWhatNeedsANewRenderer) {
  const scene::Camera cam = cameraFor({-1, 0, 0});
  render::RendererSettings rs = baseSettings();
  rs.mode = render::RenderMode::Reference;
  {
    scene::Scene live = liveScene(90.0f, 1.0f);
    render::Renderer r(gpuContext(), live, rs);
    const ImageF before = renderFrames(r, cam, 1, true);
    live.environmentMap->setIntensity(0.0f);
    EXPECT_FALSE(r.updateEnvironment());
    live.environmentMap->setIntensity(1.0f);
    live.environmentMap = liveScene(0.0f, 1.0f).environmentMap;  // an equal map, but another one
    EXPECT_FALSE(r.updateEnvironment());
    // Nothing changed: one more batch continues the old running sum (the reference restarts
    // only for a new camera), as a second batch of a renderer of the old scene does.
    const ImageF continued = renderFrames(r, cam, 1, true);
    const scene::Scene oldScene = liveScene(90.0f, 1.0f);
    render::Renderer old(gpuContext(), oldScene, rs);
    EXPECT_EQ(continued.rgba, renderFrames(old, cam, 2, true).rgba);
    EXPECT_NE(continued.rgba, before.rgba);
  }
  {
    scene::Scene dark = liveScene(90.0f, 0.0f);
    render::Renderer r(gpuContext(), dark, rs);
    dark.environmentMap->setIntensity(1.0f);
    EXPECT_FALSE(r.updateEnvironment());
  }
}

// ---- Which scene settings the viewer applies without loading the scene again -------------

// Changes the `target`-th field a settings struct's visit() lists to another valid value, and
// notes its name and Apply.
struct ChangeOneField {
  size_t target = 0;
  size_t index = 0;
  std::string name;
  settings::Apply apply = settings::Apply::Launch;

  template <typename T, typename... Extra>
  void operator()(T& field, const settings::Info& info, Extra&&... extra) {
    if (index++ != target) return;
    name = std::string(info.name);
    apply = info.apply;
    change(field, extra...);
  }
  static void change(std::string& field) { field += "x"; }
  static void change(bool& field) { field = !field; }
  template <typename T>
  static void change(T& field, settings::Range<T> range) {
    field = field < range.hi ? T(field + T(1)) : T(field - T(1));
  }
  template <typename E>
  static void change(E& field, settings::Choices<E> choices) {
    for (const auto& c : choices) {
      if (c.value != field) {
        field = c.value;
        return;
      }
    }
  }
};

// Each SceneOptions field changed alone needs a reload exactly when it is not Apply::Live, and
// the live ones are the environment's rotation, intensity and visibility.
TEST(EnvironmentLive, OnlyTheLiveSceneSettingsSkipTheReload) {
  app::SceneOptions base;
  base.environment = "sky.hdr";
  std::vector<std::string> live;
  for (size_t i = 0;; ++i) {
    app::SceneOptions changed = base;
    ChangeOneField v;
    v.target = i;
    changed.visit(v);
    if (v.name.empty()) break;  // past the last field
    ASSERT_FALSE(changed == base) << v.name << " did not change";
    EXPECT_EQ(app::sceneReloadNeeded(base, changed), v.apply != settings::Apply::Live) << v.name;
    if (v.apply == settings::Apply::Live) live.push_back(v.name);
  }
  EXPECT_EQ(live, (std::vector<std::string>{"environment-rotation", "environment-intensity", "environment-visible"}));
  app::SceneOptions all = base;
  all.environmentRotation = 45.0f;
  all.environmentIntensity = 3.0f;
  all.environmentVisible = false;
  EXPECT_FALSE(app::sceneReloadNeeded(base, all));
  all.scene = "builtin:plane";
  EXPECT_TRUE(app::sceneReloadNeeded(base, all));
  EXPECT_FALSE(app::sceneReloadNeeded(base, base));
}

// What the viewer does on a live change: app::applyEnvironmentLive on the loaded scene, then
// Renderer::updateEnvironment, gives the image a setup loaded with the new options renders
// (a map file; real time with default ReSTIR settings and temporal history).
TEST_F(EnvironmentGpu, ApplyEnvironmentLiveMatchesALoadedSetup) {
  SkyWithSun f;
  f.sunDirection = glm::normalize(glm::vec3(0.0f, 1.0f, -1.0f));
  f.sunAngularRadius = 0.1f;
  f.sunRadiance = glm::vec3(30.0f);
  const std::string file = (tempDir() / "live_sky.hdr").string();
  writeHdrFile(file, 64, 32, rasterizeMap(64, 32, f));
  app::SceneOptions options;
  options.scene = "builtin:plane";
  options.environment = file;
  render::RendererSettings rs;
  rs.width = rs.height = kSize;
  app::Setup setup = app::loadSetup(options);
  render::Renderer r(gpuContext(), setup.scene, rs);
  const ImageF before = renderFrames(r, setup.base, 2, false);
  options.environmentRotation = 120.0f;
  options.environmentIntensity = 0.5f;
  options.environmentVisible = false;
  app::applyEnvironmentLive(options, setup.scene);
  ASSERT_TRUE(r.updateEnvironment());
  const ImageF after = renderFrames(r, setup.base, 2, false);
  const app::Setup loaded = app::loadSetup(options);
  render::Renderer fresh(gpuContext(), loaded.scene, rs);
  EXPECT_EQ(after.rgba, renderFrames(fresh, loaded.base, 2, false).rgba);
  EXPECT_LT(imageMean(after), 0.8 * imageMean(before));
}

// ---- Importance against uniform sampling at equal time (docs/quality.md) ----------------------

// A Lambert ground (albedo 0.5) with six box occluders under a high-contrast map: a sky of 0.3 to
// 0.8 and a sun of radius 0.02 rad at 35 degrees elevation, 4000 times the sky (a 1024 x 512
// map). Reference: reference mode with importance sampling, RESTIR_ENV_QUALITY_REF samples per
// pixel (default 512), its own relMSE estimated from its first half against the whole. Measured:
// one real-time frame (ReSTIR spatiotemporal, the defaults, after 7 frames of history at a still
// camera) and one reference-mode frame of 4 spp, each with --environment-sampling importance and
// uniform: relMSE against the reference, wall-clock ms per frame (lavapipe), and the ratio.
// Size RESTIR_ENV_QUALITY_SIZE (WxH, default 256x144). Run with --gtest_also_run_disabled_tests.
uint32_t envUint(const char* name, uint32_t fallback) {
  const char* v = std::getenv(name);
  return v ? uint32_t(std::stoul(v)) : fallback;
}

TEST(EnvironmentQuality, DISABLED_ImportanceAgainstUniformSampling) {
  uint32_t W = 256, H = 144;
  if (const char* size = std::getenv("RESTIR_ENV_QUALITY_SIZE")) {
    ASSERT_EQ(std::sscanf(size, "%ux%u", &W, &H), 2) << "RESTIR_ENV_QUALITY_SIZE=WxH";
  }
  const uint32_t refSpp = envUint("RESTIR_ENV_QUALITY_REF", 512);
  TestScene t;
  t.addQuad({0, 0, 0}, {20, 0, 0}, {0, 0, 20}, makeMaterial({0.5f, 0.5f, 0.5f, 1.0f}, 1.0f, 0.0f));
  scene::Mesh boxes;
  boxes.name = "occluders";
  scene::Primitive prim;
  for (int i = 0; i < 6; ++i) {
    const glm::vec3 centre(-3.0f + 1.3f * float(i), 0.5f + 0.15f * float(i % 3), -1.0f - 0.8f * float(i % 2));
    scene::appendBox(prim, centre, glm::vec3(0.35f, 0.5f + 0.15f * float(i % 3), 0.35f), /*inward=*/false);
  }
  prim.material = uint32_t(t.scene.materials.size());
  t.scene.materials.push_back(makeMaterial({0.7f, 0.7f, 0.7f, 1.0f}, 1.0f, 0.0f));
  boxes.primitives.push_back(std::move(prim));
  t.scene.meshes.push_back(std::move(boxes));
  scene::Instance inst;
  inst.name = "occluders";
  inst.mesh = uint32_t(t.scene.meshes.size() - 1);
  t.scene.instances.push_back(inst);
  SkyWithSun f;
  f.zenith = glm::vec3(0.3f);
  f.horizon = glm::vec3(0.8f);
  f.ground = glm::vec3(0.3f);
  const float elevation = glm::radians(35.0f);
  f.sunDirection = glm::normalize(glm::vec3(0.6f * std::cos(elevation), std::sin(elevation), -0.8f * std::cos(elevation)));
  f.sunAngularRadius = 0.02f;
  f.sunRadiance = glm::vec3(2000.0f);
  t.scene.environmentMap = makeMap(1024, 512, rasterizeMap(1024, 512, f));
  const scene::Camera cam = lookAt({0.0f, 4.0f, 6.0f}, {0.0f, 0.0f, -1.0f}, glm::radians(45.0f));
  render::FrameInput in;
  in.camera = in.prevCamera = cam;

  render::RendererSettings rs;
  rs.width = W;
  rs.height = H;
  rs.direct.lambertOnly = true;
  rs.indirect.bounces = 2;
  auto referenceImage = [&](const scene::Scene& s, uint32_t spp, ImageF* half) {
    render::RendererSettings r = rs;
    r.mode = render::RenderMode::Reference;
    render::Renderer renderer(gpuContext(), s, r);
    for (uint32_t done = 0; done < spp; done += 16) {
      renderer.renderReference(in, std::min(16u, spp - done));
      if (half && done + 16 == spp / 2) *half = renderer.readback(Aov::Color);
    }
    return renderer.readback(Aov::Color);
  };
  ImageF half;
  const ImageF reference = referenceImage(t.scene, refSpp, &half);
  const double referenceError = compareImages(half, reference).relMse;
  std::cout << fmt::format("environment quality {}x{}: reference {} spp, its own relMSE ~{:.3g} (half vs all)\n", W,
                           H, refSpp, referenceError);
  struct Row {
    double relMse = 0.0, ms = 0.0;
  };
  auto measure = [&](scene::EnvironmentSampling sampling, bool realtime) {
    scene::Scene s = t.scene;
    s.environmentSampling = sampling;
    render::RendererSettings r = rs;
    if (!realtime) r.mode = render::RenderMode::Reference;
    render::Renderer renderer(gpuContext(), s, r);
    Row row;
    if (realtime) {
      for (uint32_t frame = 0; frame < 7; ++frame) {
        in.frameIndex = frame;
        renderer.render(in);
      }
      in.frameIndex = 7;
    } else {
      renderer.renderReference(in, 1);  // compiles and warms up; restarted below by a camera change
      render::FrameInput other = in;
      other.camera.position.x += 1e-3f;
      renderer.renderReference(other, 1);
    }
    const auto start = std::chrono::steady_clock::now();
    if (realtime) {
      renderer.render(in);
    } else {
      renderer.renderReference(in, 4);
    }
    const ImageF img = renderer.readback(Aov::Color);
    row.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    row.relMse = compareImages(img, reference).relMse;
    return row;
  };
  for (bool realtime : {true, false}) {
    const Row imp = measure(scene::EnvironmentSampling::Importance, realtime);
    const Row uni = measure(scene::EnvironmentSampling::Uniform, realtime);
    // Equal time: relMSE falls as 1 / samples, so a mode that takes longer is charged its ratio.
    const double slowest = std::max(imp.ms, uni.ms);
    const double impEqual = imp.relMse * imp.ms / slowest, uniEqual = uni.relMse * uni.ms / slowest;
    std::cout << fmt::format("{}: importance relMSE {:.4g} ({:.0f} ms), uniform {:.4g} ({:.0f} ms); equal time "
                             "{:.4g} vs {:.4g}, uniform / importance {:.3g}\n",
                             realtime ? "restir frame" : "reference 4 spp", imp.relMse, imp.ms, uni.relMse, uni.ms,
                             impEqual, uniEqual, uniEqual / impEqual);
    EXPECT_LT(imp.relMse, uni.relMse);
    EXPECT_GT(imp.relMse, referenceError) << "the reference is not converged enough to rank the two";
  }
}

// ---- The command line -------------------------------------------------------------------------

RunResult run(const std::string& args) { return runCommand(std::string(RESTIR_BINARY) + " " + args); }

// A map file on the command line renders (exit 0); a missing, truncated or unknown-format map
// gives one line naming the file and a non-zero exit code, before any frame.
TEST(EnvironmentMapCli, MapFilesRenderAndBadOnesFailInOneLine) {
  const auto dir = tempDir();
  const std::string good = (dir / "sky.hdr").string();
  const SunDisc d;
  writeHdrFile(good, d.width, d.height, d.texels());
  const std::string out = (dir / "out.exr").string();
  const RunResult ok = run("render --quiet --validate --width 16 --height 16 --scene builtin:plane --environment " +
                           good + " --environment-rotation 30 --environment-intensity 2 --environment-visible off "
                           "--out " + out);
  EXPECT_EQ(ok.exitCode, 0) << ok.output;

  const std::string truncated = (dir / "truncated.hdr").string();
  {
    std::vector<uint8_t> bytes;
    FILE* in = std::fopen(good.c_str(), "rb");
    ASSERT_NE(in, nullptr);
    int c;
    while ((c = std::fgetc(in)) != EOF) bytes.push_back(uint8_t(c));
    std::fclose(in);
    FILE* o = std::fopen(truncated.c_str(), "wb");
    ASSERT_NE(o, nullptr);
    std::fwrite(bytes.data(), 1, bytes.size() / 2, o);
    std::fclose(o);
  }
  const std::string notAMap = (dir / "garbage.exr").string();
  {
    FILE* o = std::fopen(notAMap.c_str(), "wb");
    ASSERT_NE(o, nullptr);
    std::fputs("not an OpenEXR file\n", o);
    std::fclose(o);
  }
  for (const std::string& bad : {(dir / "missing.hdr").string(), truncated, notAMap}) {
    const RunResult r = run("render --quiet --width 8 --height 8 --environment " + bad + " --out " + out);
    EXPECT_NE(r.exitCode, 0) << bad;
    EXPECT_EQ(lineCount(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(std::filesystem::path(bad).filename().string()), std::string::npos) << r.output;
  }
}

// The new settings are declared once: --print-settings lists them with their values.
TEST(EnvironmentMapCli, PrintSettingsListsTheEnvironmentSettings) {
  const RunResult r = run("render --print-settings --environment-rotation 30 --environment-intensity 2 "
                          "--environment-visible off");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("--environment-rotation 30"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--environment-intensity 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--environment-visible off"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace restir::test
