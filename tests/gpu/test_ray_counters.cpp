// The per-pass ray counters (shared/ray_counters.h, Renderer::takeRayCounts) and the bench JSON
// built on them: exact counts on a scene where every pass's rays per pixel are known.
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "common/run_command.h"
#include "gpu_test_util.h"

namespace restir::test {
namespace {

constexpr uint32_t kW = 48, kH = 32;

// A 2 m square plane seen from 4 m with a 45 degree field of view (it covers the middle of the
// image; the rest misses), lit by a point light between the camera and the plane, so every
// surface pixel's reservoir holds the light with a positive target.
TestScene planeUnderPointLight() {
  TestScene t;
  t.addQuad({0, 0, 0}, {1, 0, 0}, {0, -1, 0}, makeMaterial({0.8f, 0.8f, 0.8f, 1}, 1, 0));
  scene::PunctualLight light;
  light.position = {0, 0, 2};
  light.intensity = 5.0f;
  t.scene.punctualLights.push_back(light);
  return t;
}

render::FrameInput stillAt(const scene::Camera& c, uint32_t frame) {
  render::FrameInput in;
  in.camera = in.prevCamera = c;
  in.frameIndex = frame;
  return in;
}

class RayCounters : public GpuTest {};

// The G-buffer traces one primary ray per pixel; ReSTIR DI's initial pass one visibility ray per
// surface pixel (visibility reuse) and shade one final shadow ray per surface pixel; nothing is
// counted while counting is off, and each take starts from zero.
TEST_F(RayCounters, CountsEachPassesRaysExactly) {
  const TestScene t = planeUnderPointLight();
  const scene::Camera cam = lookAt({0, 0, 4}, {0, 0, 0}, glm::radians(45.0f));
  render::RendererSettings rs;
  rs.width = kW;
  rs.height = kH;
  rs.indirect.mode = passes::IndirectMode::Off;
  render::Renderer r(ctx(), t.scene, rs);
  r.render(stillAt(cam, 0));
  EXPECT_TRUE(r.takeRayCounts().empty()) << "rays counted while counting was off";

  const ImageF position = r.readbackTarget(render::GBufferTarget::Position);
  uint64_t surface = 0;
  for (uint32_t p = 0; p < kW * kH; ++p) surface += position.rgba[p * 4 + 3] > 0.0f ? 1 : 0;
  ASSERT_GT(surface, uint64_t(kW * kH / 8));
  ASSERT_LT(surface, uint64_t(kW * kH)) << "the plane must leave background pixels";

  r.setRayCounting(true);
  constexpr uint32_t kFrames = 3;
  for (uint32_t f = 1; f <= kFrames; ++f) r.render(stillAt(cam, f));
  r.setRayCounting(false);
  const auto counts = r.takeRayCounts();
  EXPECT_EQ(counts.at("gbuffer"), uint64_t(kFrames) * kW * kH);
  EXPECT_EQ(counts.at("initial"), kFrames * surface);
  EXPECT_EQ(counts.at("shade"), kFrames * surface);
  EXPECT_EQ(counts.count("indirect"), 0u);
  EXPECT_EQ(counts.count("temporal"), 0u) << "biased temporal reuse traces nothing";
  EXPECT_TRUE(r.takeRayCounts().empty()) << "takeRayCounts must zero the counters";

  // With the path tracer a surface pixel traces its first bounce ray unless the BRDF sample
  // leaves below the surface (the GGX lobe can), and per reflection at most a bounce and a
  // shadow ray.
  rs.indirect.mode = passes::IndirectMode::Path;
  r.applySettings(rs);
  r.setRayCounting(true);
  r.render(stillAt(cam, kFrames + 1));
  r.setRayCounting(false);
  const auto withPaths = r.takeRayCounts();
  EXPECT_GT(withPaths.at("indirect"), surface * 9 / 10);
  EXPECT_LE(withPaths.at("indirect"), surface * 2 * rs.indirect.bounces);
  EXPECT_EQ(withPaths.at("gbuffer"), uint64_t(kW) * kH);
}

// ReSTIR GI's initial pass follows the path tracer's stream: the same first bounce and the same
// next-event estimates, so without Russian roulette (rr-start past the bounce limit) it traces
// exactly the rays the indirect pass does. Its roulette sees the throughput from x_s on, not the
// first bounce's weight (pathRadianceImpl: L_o(x_s) is reused at other receivers), so with the
// roulette on its paths end less often: more rays, never fewer. The camera looks down inside a
// closed box, so paths go on until the roulette or the bounce limit ends them.
TEST_F(RayCounters, GiInitialTracesThePathTracersRays) {
  TestScene t;
  const scene::Material white = makeMaterial({0.85f, 0.85f, 0.85f, 1}, 0.7f, 0);
  t.addQuad({0, 0, 0}, {1, 0, 0}, {0, -1, 0}, white);    // floor
  t.addQuad({0, 0, 2.5f}, {1, 0, 0}, {0, 1, 0}, white);  // ceiling
  t.addQuad({1, 0, 1.25f}, {0, 1, 0}, {0, 0, 1.25f}, white);
  t.addQuad({-1, 0, 1.25f}, {0, 0, 1.25f}, {0, 1, 0}, white);
  t.addQuad({0, 1, 1.25f}, {0, 0, 1.25f}, {1, 0, 0}, white);
  t.addQuad({0, -1, 1.25f}, {1, 0, 0}, {0, 0, 1.25f}, white);
  scene::PunctualLight light;
  light.position = {0, 0, 2};
  light.intensity = 5.0f;
  t.scene.punctualLights.push_back(light);
  const scene::Camera cam = lookAt({0, 0, 1.5f}, {0, 0, 0}, glm::radians(45.0f));
  render::RendererSettings rs;
  rs.width = kW;
  rs.height = kH;
  rs.indirect.bounces = 4;
  rs.indirect.mode = passes::IndirectMode::Path;
  rs.restirGi.reuse = passes::ReuseMode::None;
  render::Renderer r(ctx(), t.scene, rs);
  auto counted = [&]() {
    r.setRayCounting(true);
    r.render(stillAt(cam, 7));
    r.setRayCounting(false);
    return r.takeRayCounts();
  };
  const auto path = counted();
  rs.indirect.mode = passes::IndirectMode::RestirGi;
  r.applySettings(rs);
  const auto gi = counted();
  const uint64_t surface = path.at("shade");
  EXPECT_EQ(surface, uint64_t(kW) * kH) << "the floor must fill the image";
  EXPECT_GT(path.at("indirect"), surface * 4) << "paths must go on past their first bounces for the roulette to matter";
  // The first bounce's weight (0.85 x the BRDF sampling weight) is out of GI's roulette.
  EXPECT_GT(gi.at("gi-initial"), path.at("indirect") * 21 / 20);
  // No roulette: the same rays.
  rs.indirect.rrStart = rs.indirect.bounces + 1;
  rs.indirect.mode = passes::IndirectMode::Path;
  r.applySettings(rs);
  const auto pathNoRr = counted();
  rs.indirect.mode = passes::IndirectMode::RestirGi;
  r.applySettings(rs);
  const auto giNoRr = counted();
  EXPECT_GT(pathNoRr.at("indirect"), path.at("indirect"));
  EXPECT_EQ(giNoRr.at("gi-initial"), pathNoRr.at("indirect"));
}

// `restir bench` reports each tracing pass's rays per frame, and with --trace-limits the bare
// traces' counters agree with their output images and each pass gets a fraction of its bare trace.
TEST(RayCounterBench, BenchJsonHasRaysPerFrameAndThroughput) {
  const auto dir = std::filesystem::temp_directory_path() / ("restir_rays_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string json = (dir / "bench.json").string();
  const RunResult r = runCommand(std::string(RESTIR_BINARY) + " bench --width 24 --height 16 --frames 2 --warmup 1 " +
                                 "--indirect off --trace-limits --quiet --json " + json);
  ASSERT_EQ(r.exitCode, 0) << r.output;
  std::ifstream in(json);
  const nlohmann::json meta = nlohmann::json::parse(in)["meta"];
  EXPECT_DOUBLE_EQ(meta["rays_per_frame"]["gbuffer"].get<double>(), 24.0 * 16.0);
  EXPECT_GT(meta["rays_per_frame"]["shade"].get<double>(), 0.0);
  for (const char* kind : {"primary", "shadow", "random"}) {
    const nlohmann::json& l = meta["trace_limits"][kind];
    EXPECT_EQ(l["rays_counted"].get<double>(), l["rays"].get<double>()) << kind;
  }
  EXPECT_DOUBLE_EQ(meta["trace_limits"]["primary"]["rays"].get<double>(), 24.0 * 16.0);
  const nlohmann::json& g = meta["ray_throughput"]["gbuffer"];
  EXPECT_EQ(g["bare"], "primary");
  EXPECT_GT(g["fraction_of_bare"].get<double>(), 0.0);
  EXPECT_EQ(meta["ray_throughput"]["shade"]["bare"], "shadow");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace restir::test
