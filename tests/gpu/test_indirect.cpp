// Indirect lighting (src/passes/indirect) and the reference path tracer (src/passes/reference):
// the emissive furnace (closed form), the reference against Cycles' Lambert renders, and
// real-time ReSTIR + indirect converging to the reference. Tolerances come from sample counts.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/test_paths.h"
#include "common/test_stats.h"
#include "core/metrics.h"
#include "common/converged_image.h"
#include "gpu_test_util.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

using render::Aov;




// ---- Furnace ----------------------------------------------------------------------------------

// A closed box (2 m cube, faces inward) of Lambertian albedo rho whose walls all emit Le, seen
// from its centre. Every point sees only the walls, so the radiance after k reflections is
// Le rho^k and paths of up to N reflections give L_N = Le (1 - rho^(N+1)) / (1 - rho)
// (-> Le / (1 - rho)): emission (composite) + direct (paths of 1 reflection) + indirect (2 .. N).
scene::Scene furnaceBox(float rho, float Le) {
  scene::Scene s;
  s.source = "furnace box";
  scene::Material m = makeMaterial(glm::vec4(rho, rho, rho, 1.0f), 1.0f, 0.0f);
  m.emissiveFactor = glm::vec3(Le);
  m.emissiveStrength = 1.0f;
  s.materials.push_back(m);
  scene::Mesh mesh;
  mesh.name = "box";
  scene::Primitive prim;
  scene::appendBox(prim, glm::vec3(0.0f), glm::vec3(1.0f), /*inward=*/true);
  prim.material = 0;
  mesh.primitives.push_back(std::move(prim));
  s.meshes.push_back(std::move(mesh));
  scene::Instance inst;
  inst.name = "box";
  inst.mesh = 0;
  s.instances.push_back(inst);
  scene::collectEmissiveTriangles(s);
  return s;
}

constexpr uint32_t kFurnaceSize = 32;
constexpr float kRho = 0.5f, kLe = 1.0f;

double furnaceExpected(uint32_t bounces) {
  return double(kLe) * (1.0 - std::pow(double(kRho), double(bounces + 1))) / (1.0 - double(kRho));
}

// Seen from the box's centre.
scene::Camera furnaceCamera() { return lookAt({0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 1.2f); }

render::RendererSettings furnaceSettings(uint32_t bounces, uint32_t rrStart) {
  render::RendererSettings rs;
  rs.width = rs.height = kFurnaceSize;
  rs.direct.mode = passes::DirectMode::Power;  // independent frames: each frame is an independent estimate
  rs.direct.lambertOnly = true;
  rs.indirect.bounces = bounces;
  rs.indirect.rrStart = rrStart;
  rs.indirect.candidates = 4;
  return rs;
}

struct FurnaceResult {
  MeanSe color, direct, indirect;
  double worstRegionSigma = 0.0;  // largest |region mean - expected| / its standard error
  std::string worstRegion;
};

// F frames; per frame the image means of colour, direct and indirect, and the colour means of
// 8 x 8-pixel regions (frames are independent: power light sampling and a path pass without
// history, so the spread over frames gives each mean's standard error). Regions rather than
// pixels: one pixel's next-event estimate is heavy-tailed (a light close to a corner), so its
// sample variance over a few dozen frames is unreliable; a region mean of 64 pixels is close to
// normal.
FurnaceResult runFurnace(const scene::Scene& s, const scene::Camera& cam, const render::RendererSettings& rs,
                         uint32_t frames, double expected) {
  render::Renderer r(gpuContext(), s, rs);
  constexpr uint32_t kRegion = 8;
  const uint32_t rx = rs.width / kRegion, ry = rs.height / kRegion;
  std::vector<double> color, direct, indirect;
  std::vector<std::vector<double>> regions(size_t(rx) * ry);
  for (uint32_t f = 0; f < frames; ++f) {
    render::FrameInput in;
    in.camera = in.prevCamera = cam;
    in.frameIndex = f;
    r.render(in);
    const ImageF c = r.readback(Aov::Color);
    EXPECT_TRUE(allFinite(c));
    color.push_back(imageMean(c));
    direct.push_back(imageMean(r.readback(Aov::Direct)));
    indirect.push_back(imageMean(r.readback(Aov::Indirect)));
    for (uint32_t j = 0; j < ry; ++j)
      for (uint32_t i = 0; i < rx; ++i) {
        double sum = 0.0;
        for (uint32_t y = j * kRegion; y < (j + 1) * kRegion; ++y)
          for (uint32_t x = i * kRegion; x < (i + 1) * kRegion; ++x) sum += rgbMean(c.at(x, y));
        regions[size_t(j) * rx + i].push_back(sum / (kRegion * kRegion));
      }
  }
  FurnaceResult res{meanSe(color), meanSe(direct), meanSe(indirect), 0.0, {}};
  for (size_t k = 0; k < regions.size(); ++k) {
    const MeanSe m = meanSe(regions[k]);
    const double sigma = std::abs(m.mean - expected) / std::max(m.se, 1e-6 * expected);
    if (sigma > res.worstRegionSigma) {
      res.worstRegionSigma = sigma;
      res.worstRegion = fmt::format("region {} mean {:.5f} se {:.5f}", k, m.mean, m.se);
    }
  }
  return res;
}

class IndirectFurnace : public GpuTest {};

// No Russian roulette (rrStart past the last bounce): L_3 = 1 + 1/2 + 1/4 + 1/8 = 1.875; the
// direct part alone must be rho Le = 0.5 and the indirect part Le (rho^2 + rho^3) = 0.375.
// Image means over F independent frames: |error| < 4 standard errors + 0.2 % (float maths);
// every 8 x 8 region's mean within 4.5 of its own standard errors (16 regions: a false alarm
// probability of about 1e-4). The standard error of the mean must itself be < 0.25 %, so a
// 1 % bias could not hide in the noise.
TEST_F(IndirectFurnace, ThreeBouncesGiveTheGeometricSeries) {
  const uint32_t bounces = 3, frames = 48;
  const double expected = furnaceExpected(bounces);
  const FurnaceResult r = runFurnace(furnaceBox(kRho, kLe), furnaceCamera(), furnaceSettings(bounces, /*rrStart=*/100), frames,
                                    expected);
  std::cout << fmt::format("furnace N=3: colour {:.5f} +- {:.5f} (expected {:.5f}), direct {:.5f}, indirect {:.5f}, "
                           "worst region {:.2f} sigma ({})\n",
                           r.color.mean, r.color.se, expected, r.direct.mean, r.indirect.mean, r.worstRegionSigma,
                           r.worstRegion);
  RecordProperty("colour_mean", fmt::format("{:.5f}", r.color.mean));
  EXPECT_NEAR(r.color.mean, expected, 4.0 * r.color.se + 2e-3 * expected);
  EXPECT_NEAR(r.direct.mean, kRho * kLe, 4.0 * r.direct.se + 2e-3);
  EXPECT_NEAR(r.indirect.mean, kLe * (kRho * kRho + kRho * kRho * kRho), 4.0 * r.indirect.se + 2e-3);
  EXPECT_LT(r.color.se, 2.5e-3 * expected);
  EXPECT_LT(r.worstRegionSigma, 4.5);
}

// Long paths with Russian roulette from the second reflection on: L_16 = Le / (1 - rho) up to
// rho^17 = 8e-6 relative. Same tolerances; roulette adds variance, not bias.
TEST_F(IndirectFurnace, ManyBouncesWithRouletteGiveLeOverOneMinusRho) {
  const uint32_t bounces = 16, frames = 48;
  const double expected = furnaceExpected(bounces);
  const FurnaceResult r = runFurnace(furnaceBox(kRho, kLe), furnaceCamera(), furnaceSettings(bounces, /*rrStart=*/2), frames,
                                    expected);
  std::cout << fmt::format("furnace N=16 RR: colour {:.5f} +- {:.5f} (expected {:.5f}, Le/(1-rho) = {:.5f}), worst "
                           "region {:.2f} sigma\n",
                           r.color.mean, r.color.se, expected, kLe / (1.0 - kRho), r.worstRegionSigma);
  RecordProperty("colour_mean", fmt::format("{:.5f}", r.color.mean));
  EXPECT_NEAR(r.color.mean, expected, 4.0 * r.color.se + 2e-3 * expected);
  EXPECT_NEAR(r.color.mean, kLe / (1.0 - kRho), 4.0 * r.color.se + 2e-3 * expected);
  EXPECT_LT(r.color.se, 2.5e-3 * expected);
  EXPECT_LT(r.worstRegionSigma, 4.5);
}

// The reference path tracer in the same furnace: its own camera rays, emission, next-event
// estimation at every vertex. The running mean of S samples per pixel is read back from B
// renderers with different seeds (independent), so the spread of their image means gives the
// standard error. The same image for the same seed, whatever the batching.
TEST_F(IndirectFurnace, ReferenceModeGivesTheGeometricSeriesAndIsDeterministic) {
  const scene::Scene s = furnaceBox(kRho, kLe);
  const scene::Camera cam = furnaceCamera();
  render::RendererSettings rs = furnaceSettings(4, 2);
  rs.mode = render::RenderMode::Reference;
  rs.direct.lambertOnly = true;
  const double expected = furnaceExpected(4);
  std::vector<double> means;
  ImageF first;
  for (uint32_t b = 0; b < 8; ++b) {
    rs.seed = 1000 + b;
    render::Renderer r(gpuContext(), s, rs);
    render::FrameInput in;
    in.camera = in.prevCamera = cam;
    r.renderReference(in, 8);
    EXPECT_EQ(r.referenceSamples(), 8u);
    const ImageF img = r.readback(Aov::Color);
    EXPECT_TRUE(allFinite(img));
    means.push_back(imageMean(img));
    if (b == 0) first = img;
  }
  const MeanSe m = meanSe(means);
  std::cout << fmt::format("reference furnace N=4: {:.5f} +- {:.5f} (expected {:.5f})\n", m.mean, m.se, expected);
  EXPECT_NEAR(m.mean, expected, 4.0 * m.se + 2e-3 * expected);
  EXPECT_LT(m.se, 2.5e-3 * expected);

  // Seed 1000 again, as 3 + 5 samples: the streams depend on (pixel, sample index, seed) only.
  rs.seed = 1000;
  render::Renderer again(gpuContext(), s, rs);
  render::FrameInput in;
  in.camera = in.prevCamera = cam;
  again.renderReference(in, 3);
  again.renderReference(in, 5);
  const ImageF img = again.readback(Aov::Color);
  double worst = 0.0;
  for (size_t i = 0; i < img.rgba.size(); ++i) worst = std::max(worst, double(std::abs(img.rgba[i] - first.rgba[i])));
  EXPECT_LT(worst, 1e-5 * expected);
}

// ---- Reference against Cycles -----------------------------------------------------------------

// The 2x2 box average of an image (a box-filtered render at half resolution).
ImageF downscale2(const ImageF& src) {
  ImageF out(src.width / 2, src.height / 2);
  for (uint32_t y = 0; y < out.height; ++y)
    for (uint32_t x = 0; x < out.width; ++x)
      for (int c = 0; c < 4; ++c) {
        out.rgba[(size_t(y) * out.width + x) * 4 + size_t(c)] =
            0.25f * (src.at(2 * x, 2 * y)[c] + src.at(2 * x + 1, 2 * y)[c] + src.at(2 * x, 2 * y + 1)[c] +
                     src.at(2 * x + 1, 2 * y + 1)[c]);
      }
  return out;
}

struct CyclesReference {
  std::string file;  // the .exr.json's name in reference/
  ImageF image;  // at half the reference's resolution
  scene::Camera camera;
  uint32_t maxBounces = 8;
};

// Reads cycles-lambert_*.exr (or cycles_*.exr with lambert = false) and its .exr.json: camera,
// resolution, Cycles' max bounces (indirect bounces: 8 there = 9 reflections here).
std::optional<CyclesReference> loadCycles(const std::filesystem::path& dir, const std::string& prefix) {
  for (const auto& e : std::filesystem::directory_iterator(dir / "reference")) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || e.path().extension() != ".exr") continue;
    if (prefix == "cycles_" && name.find("1024spp") == std::string::npos &&
        name.find("4096spp") == std::string::npos)
      continue;
    std::ifstream js(e.path().string() + ".json");
    const nlohmann::json j = nlohmann::json::parse(js);
    CyclesReference r;
    r.file = name + ".json";
    r.image = downscale2(readExr(e.path().string()));
    const auto& c = j.at("camera");
    r.camera.position = glm::vec3(c["position"][0], c["position"][1], c["position"][2]);
    r.camera.forward = glm::normalize(glm::vec3(c["forward"][0], c["forward"][1], c["forward"][2]));
    r.camera.up = glm::normalize(glm::vec3(c["up"][0], c["up"][1], c["up"][2]));
    r.camera.yfov = float(c["yfov_rad"].get<double>());
    r.maxBounces = j.value("max_bounces", 8u);
    return r;
  }
  return std::nullopt;
}

// ---- Constant environment ----------------------------------------------------------------------

// A Lambert plane (albedo kRho) under a constant environment of radiance L, nothing else: every
// point sees the environment over its whole hemisphere and the plane never sees itself, so the
// reflected radiance is rho L after one reflection and nothing more, whatever --bounces says.
scene::Scene planeUnderEnvironment(float environment) {
  TestScene t;
  t.addQuad({0, 0, -1}, {20, 0, 0}, {0, -20, 0}, makeMaterial({kRho, kRho, kRho, 1}, 1, 0));
  t.scene.environment = glm::vec3(environment);
  return t.scene;
}

class Environment : public GpuTest {};

// Real time (power light sampling of the only light, the environment; 3 bounces):
// colour rho L, direct rho L, indirect 0, every 8 x 8 region within 4.5 of its standard errors;
// the same tolerances as the furnace.
TEST_F(Environment, LambertPlaneReflectsRhoTimesL) {
  const float L = 2.0f;
  const double expected = kRho * L;
  const scene::Camera cam = lookAt({0, 0, 4}, {0, 0, 0}, glm::radians(30.0f));
  // 512 frames: half of the uniform-sphere samples fall below the plane, so a frame is noisier
  // than in the furnace.
  const FurnaceResult r = runFurnace(planeUnderEnvironment(L), cam, furnaceSettings(3, 2), 512, expected);
  std::cout << fmt::format("plane under L = {}: colour {:.5f} +- {:.5f} (expected {:.5f}), direct {:.5f}, indirect "
                           "{:.5f}, worst region {:.2f} sigma\n",
                           L, r.color.mean, r.color.se, expected, r.direct.mean, r.indirect.mean, r.worstRegionSigma);
  EXPECT_NEAR(r.color.mean, expected, 4.0 * r.color.se + 2e-3 * expected);
  EXPECT_NEAR(r.direct.mean, expected, 4.0 * r.direct.se + 2e-3 * expected);
  EXPECT_NEAR(r.indirect.mean, 0.0, 1e-6);
  EXPECT_LT(r.color.se, 2.5e-3 * expected);
  EXPECT_LT(r.worstRegionSigma, 4.5);
}

// Reference mode (next-event estimation of the environment and BRDF rays that escape, combined
// by MIS): the same rho L; and primary rays that miss see L itself (a camera looking away).
TEST_F(Environment, ReferenceModeReflectsRhoTimesLAndShowsTheBackground) {
  const float L = 2.0f;
  const scene::Scene s = planeUnderEnvironment(L);
  render::RendererSettings rs = furnaceSettings(3, 2);
  rs.mode = render::RenderMode::Reference;
  std::vector<double> means;
  for (uint32_t b = 0; b < 8; ++b) {
    rs.seed = 2000 + b;
    render::Renderer r(gpuContext(), s, rs);
    render::FrameInput in;
    in.camera = in.prevCamera = lookAt({0, 0, 4}, {0, 0, 0}, glm::radians(30.0f));
    r.renderReference(in, 8);
    means.push_back(imageMean(r.readback(Aov::Color)));
  }
  const MeanSe m = meanSe(means);
  std::cout << fmt::format("reference, plane under L = {}: {:.5f} +- {:.5f} (expected {:.5f})\n", L, m.mean, m.se,
                           kRho * L);
  EXPECT_NEAR(m.mean, kRho * L, 4.0 * m.se + 2e-3 * kRho * L);
  EXPECT_LT(m.se, 2.5e-3 * kRho * L);

  render::Renderer away(gpuContext(), s, rs);
  render::FrameInput in;
  in.camera = in.prevCamera = lookAt({0, 0, 4}, {0, 0, 8}, glm::radians(30.0f));
  away.renderReference(in, 2);
  EXPECT_NEAR(imageMean(away.readback(Aov::Color)), L, 1e-5);
  render::RendererSettings realtime = furnaceSettings(3, 2);
  render::Renderer rt(gpuContext(), s, realtime);
  rt.render(in);
  EXPECT_NEAR(imageMean(rt.readback(Aov::Color)), L, 1e-5) << "the real-time background";
}

ImageF renderReferenceMode(const scene::Scene& s, const scene::Camera& cam, uint32_t w, uint32_t h, uint32_t spp,
                           uint32_t bounces, bool lambert, uint32_t seed) {
  render::RendererSettings rs;
  rs.width = w;
  rs.height = h;
  rs.mode = render::RenderMode::Reference;
  rs.direct.lambertOnly = lambert;
  rs.indirect.bounces = bounces;
  rs.seed = seed;
  render::Renderer r(gpuContext(), s, rs);
  render::FrameInput in;
  in.camera = in.prevCamera = cam;
  while (r.referenceSamples() < spp) {
    in.frameIndex = r.referenceSamples();
    r.renderReference(in, std::min(r.referenceBatchSize(), spp - r.referenceSamples()));
  }
  return r.readback(Aov::Color);
}

// Reference mode (32 spp, Cycles' bounce limit, seed 7) against a Cycles reference: the error,
// printed and recorded as test properties (mean_ratio, relmse) for docs/quality.md.
ImageError compareWithCycles(const std::string& name, const scene::Scene& s, const CyclesReference& ref, bool lambert) {
  const ImageF img = renderReferenceMode(s, ref.camera, ref.image.width, ref.image.height, 32, ref.maxBounces + 1,
                                         lambert, 7);
  EXPECT_TRUE(allFinite(img));
  const ImageError e = compareImages(img, ref.image);
  std::cout << fmt::format("{}: reference mean {:.5f}, Cycles {:.5f}, ratio {:.4f}, relMSE {:.4g}\n", name, e.meanA,
                           e.meanB, e.meanA / e.meanB, e.relMse);
  ::testing::Test::RecordProperty("mean_ratio", fmt::format("{:.4f}", e.meanA / e.meanB));
  ::testing::Test::RecordProperty("relmse", fmt::format("{:.4g}", e.relMse));
  return e;
}

class ReferenceVsCycles : public GpuTest, public ::testing::WithParamInterface<const char*> {};

// Lambert-only reference mode against Cycles' exact-Lambert renders, at half their resolution
// (a 2x2 box average of Cycles' 1-pixel box filter is our 1-pixel box filter there), with
// Cycles' bounce limit. Image means within 2 % (the references' own noise at 1024-4096 spp is
// well below that); the relMSE is printed and recorded for docs/quality.md.
TEST_P(ReferenceVsCycles, LambertSceneMeanWithinTwoPercent) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const std::string name = GetParam();
  const std::filesystem::path sceneDir = dir / "AnalyticLightTests" / name;
  const auto ref = loadCycles(sceneDir, "cycles-lambert_");
  ASSERT_TRUE(ref) << "no cycles-lambert reference in " << sceneDir;
  scene::Scene s = scene::loadScene((sceneDir / (name + ".gltf")).string());
  // Cycles' override is a Lambert BSDF of the base colour for every material, metals included;
  // glTF's diffuse lobe is scaled by (1 - metalness), so metalness goes to 0 here (ManyLightsRoom's
  // gold box would otherwise be black).
  for (scene::Material& m : s.materials) m.metallicFactor = 0.0f;
  const ImageError e = compareWithCycles(name, s, *ref, /*lambert=*/true);
  EXPECT_NEAR(e.meanA / e.meanB, 1.0, 0.02);
}

INSTANTIATE_TEST_SUITE_P(AnalyticLightTests, ReferenceVsCycles,
                         ::testing::Values("PointOverPlane", "SpotOverPlane", "SpotHardOverPlane",
                                           "DirectionalOverPlane", "EmissiveQuadFacing", "EmissiveSquareOverPlane",
                                           "ManyLightsRoom"),
                         [](const auto& p) { return std::string(p.param); });

class ReferenceVsCyclesPrincipled : public GpuTest, public ::testing::WithParamInterface<const char*> {};

// The scenes with a Principled-BSDF Cycles reference and a black world (restir has no
// environment light, so the references lit by a white world are not comparable): reference
// mode with the full glTF BRDF at half the reference's resolution, 32 spp, Cycles' bounce limit.
// The mean ratio and relMSE are printed and recorded for docs/quality.md, which explains the
// model differences (Disney vs Lambert diffuse, glTF's (1 - F) diffuse scaling, BLEND and
// transmission rendered opaque; on CornellBox's albedo-1 ceiling and emitter, 0.27 m apart, the
// inter-reflections amplify them to a 20 % darker image). Asserted only within 25 %: a gross
// error (emission clamped to 1, a lost light) fails it, the model differences do not.
TEST_P(ReferenceVsCyclesPrincipled, ReportsError) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const std::string name = GetParam();
  const std::filesystem::path sceneDir = dir / name;
  const auto ref = loadCycles(sceneDir, "cycles_");
  ASSERT_TRUE(ref) << "no cycles reference in " << sceneDir;
  std::ifstream js(sceneDir / "reference" / ref->file);
  const nlohmann::json j = nlohmann::json::parse(js);
  scene::Scene s = scene::loadScene((dir / j.at("scene").get<std::string>()).string());
  // Cycles' world colour is a constant environment: restir's --environment.
  const auto& world = j.at("world_rgb");
  s.environment = glm::vec3(world[0].get<float>(), world[1].get<float>(), world[2].get<float>());
  const ImageError e = compareWithCycles(name, s, *ref, /*lambert=*/false);
  EXPECT_NEAR(e.meanA / e.meanB, 1.0, 0.25);
}

INSTANTIATE_TEST_SUITE_P(SharedScenes, ReferenceVsCyclesPrincipled,
                         ::testing::Values("CornellBox", "EmissiveStrengthTest", "LightsPunctualLamp", "AlphaBlendModeTest",
                                           "Box", "DamagedHelmet", "MetalRoughSpheresNoTextures",
                                           "NormalTangentMirrorTest", "NormalTangentTest", "TextureCoordinateTest"),
                         [](const auto& p) { return std::string(p.param); });

// ---- Real time converges to the reference (Converged: common/converged_image.h) -----------------

double imageMeanSe(const Converged& c) {
  double v = 0.0;
  for (double x : c.varianceOfMean) v += x;
  return std::sqrt(v) / double(c.varianceOfMean.size());
}

class RealtimeConvergence : public GpuTest, public ::testing::WithParamInterface<const char*> {};

// Unbiased ReSTIR direct (spatiotemporal reuse, visibility reuse) + indirect (3 reflections),
// jittered primary rays, B batches of L frames each from a fresh Renderer (frames within a batch
// are correlated through the temporal history; batches are independent), against the reference
// mode (same bounces and BRDF) in B independent seeds. Both are unbiased estimates of the same
// image, so E[relMSE] = mean of (Var a + Var b) / (ref^2 + eps) with the variances of the means
// from the spread of the batches; the bound is 3x that (the relMSE of ~2000 pixel-channels
// fluctuates by far less). Image means within 1 % + 3 combined standard errors, the standard
// error required below 0.6 % (a tighter bound needs more samples than ~15 s of lavapipe give).
TEST_P(RealtimeConvergence, RestirPlusIndirectConvergesToReference) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  const std::string name = GetParam();
  const std::filesystem::path path = name == "CornellBox" ? dir / "CornellBox/glTF/cornellBox.gltf"
                                                          : dir / "AnalyticLightTests/ManyLightsRoom/ManyLightsRoom.gltf";
  const scene::Scene s = scene::loadScene(path.string());
  const scene::Camera cam = s.cameras.at(0);
  // CornellBox's small emitter is noisier: 64 frames and 128 spp per batch keep the standard
  // error of the mean under the 0.6 % below (24 and 48 gave 0.77 %).
  const bool cornell = name == "CornellBox";
  const uint32_t W = 32, H = cornell ? 24 : 18, B = 8, L = cornell ? 64 : 24, bounces = 3;
  const uint32_t referenceSpp = cornell ? 128 : 48;
  // CornellBox with the diffuse lobe only: with its mirror sphere and polished metals, paths of
  // 2-3 reflections carry caustics (light -> mirror -> wall) that both estimators find as rare
  // fireflies, and the standard error of 32x24 pixels stays ~11 % at these sample counts.
  const bool lambert = cornell;

  std::vector<ImageF> realtime, reference;
  for (uint32_t b = 0; b < B; ++b) {
    render::RendererSettings rs;
    rs.width = W;
    rs.height = H;
    rs.jitter = true;
    rs.accumulate = true;
    rs.direct.mode = passes::DirectMode::Restir;
    // Spatiotemporal reuse: the batches are independent, the frames within one are not (the
    // variance comes from the spread of the batches).
    rs.direct.reuse = passes::ReuseMode::Spatiotemporal;
    rs.direct.bias = passes::BiasMode::Unbiased;
    rs.indirect.mode = passes::IndirectMode::Path;  // unbiased (ReSTIR GI's biased default is not)
    rs.indirect.bounces = bounces;
    rs.direct.lambertOnly = lambert;
    render::Renderer r(gpuContext(), s, rs);
    for (uint32_t f = 0; f < L; ++f) {
      render::FrameInput in;
      in.camera = in.prevCamera = cam;
      in.frameIndex = 1000 * (b + 1) + f;
      r.render(in);
    }
    realtime.push_back(r.readback(Aov::Color));
    reference.push_back(renderReferenceMode(s, cam, W, H, referenceSpp, bounces, lambert, 500 + b));
  }
  const Converged a = fromBatches(realtime), ref = fromBatches(reference);
  const ImageError err = compareImages(a.mean, ref.mean);
  const double expected = expectedRelMse(a, ref);
  const double se = std::hypot(imageMeanSe(a), imageMeanSe(ref)) / err.meanB;
  std::cout << fmt::format("{}: realtime mean {:.5f}, reference {:.5f}, ratio {:.4f} (se {:.4f}); relMSE {:.4g}, "
                           "expected {:.4g}\n",
                           name, err.meanA, err.meanB, err.meanA / err.meanB, se, err.relMse, expected);
  RecordProperty("mean_ratio", fmt::format("{:.4f}", err.meanA / err.meanB));
  RecordProperty("relmse", fmt::format("{:.4g}", err.relMse));
  RecordProperty("expected_relmse", fmt::format("{:.4g}", expected));
  EXPECT_NEAR(err.meanA / err.meanB, 1.0, 0.01 + 3.0 * se);
  EXPECT_LT(se, 0.006);
  EXPECT_LT(err.relMse, 3.0 * expected);
}

// CornellBox was left out until 2026-12-13: its shadow rays towards the emissive slab from the
// ceiling ended inside the slab (shared/shadow_ray.h), so the direct pass was ~20 % dark there.
INSTANTIATE_TEST_SUITE_P(Scenes, RealtimeConvergence, ::testing::Values("ManyLightsRoom", "CornellBox"),
                         [](const auto& p) { return std::string(p.param); });

// The indirect passes compile their AOV writes (the indirect AOV and the one-reflection paths'
// share of the direct AOV) only into the pipeline of a renderer that keeps those AOVs; the one
// without them (what `bench` and the viewer run) must render the same image. builtin:default
// (its glossy floor, the environment-free sky, the emitters the first bounce finds) with the
// path tracer and with ReSTIR GI, three frames each: the colour images agree bit for bit.
class IndirectAovVariants : public GpuTest {};

TEST_F(IndirectAovVariants, PipelinesWithoutTheAovWritesRenderTheSameImage) {
  const scene::Scene s = scene::loadScene("builtin:default");
  for (const passes::IndirectMode mode : {passes::IndirectMode::Path, passes::IndirectMode::RestirGi}) {
    render::RendererSettings rs;
    rs.width = 64;
    rs.height = 36;
    rs.indirect.mode = mode;
    ImageF colour[2];
    for (int variant = 0; variant < 2; ++variant) {
      render::Renderer r(gpuContext(), s, rs, variant == 0 ? render::AovImages{} : render::AovImages::none());
      for (uint32_t f = 0; f < 3; ++f) {
        render::FrameInput in;
        in.camera = in.prevCamera = s.cameras.at(0);
        in.frameIndex = f;
        r.render(in);
      }
      colour[variant] = r.readback(Aov::Color);
    }
    ASSERT_TRUE(allFinite(colour[0]));
    EXPECT_GT(imageMean(colour[0]), 0.0);
    size_t differ = 0;
    for (size_t i = 0; i < colour[0].rgba.size(); ++i) differ += colour[0].rgba[i] != colour[1].rgba[i];
    EXPECT_EQ(differ, 0u) << (mode == passes::IndirectMode::Path ? "path" : "restir-gi");
  }
}

}  // namespace
}  // namespace restir::test
