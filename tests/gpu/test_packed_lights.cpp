// PackedLights.*: ReSTIR DI's target pHat reads the 48-byte compact light records
// (shared/light_packing.h: fp16 emission, no emissive texture) while shade's contribution f
// reads the full ones. A target only has to be positive wherever f is, so RIS (with and without
// light tiles, whose entries hold compact copies) and unbiased spatiotemporal ReSTIR must still
// converge to what the reference path tracer (full records, no pHat at all) gives, on a scene
// with a textured and an untextured emitter, two spot lights, a point light, an environment map
// and an occluder.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "common/test_stats.h"
#include "gpu_test_util.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

using render::Aov;

constexpr uint32_t kWidth = 32, kHeight = 24;

// The scene, in metres. A 40 m grey glossy floor (y = 0) that fills the view of a camera 2.5 m
// above it looking down, a diffuse occluder at 0.5 m and two emitters 1.6 m up facing down just
// outside the view (the reference box-filters each pixel, real time samples it with a jitter
// sequence: no emitter or background edge may be seen, or the two would differ there by more
// than the noise): a textured one (emissive factor 6 x a 2 x 2 sRGB texture, nearest: a black
// texel at uv (0, 0), where a pHat wrongly reading the texture through the compact record's
// zeroed uv would see nothing, an orange, a cyan and a white one) and an untextured one; two
// spots and a point light; a 16 x 8 environment map with a bright band.
scene::Scene packedLightScene() {
  TestScene t;
  const scene::Material floor = makeMaterial({0.7f, 0.7f, 0.7f, 1.0f}, 0.4f, 0.0f);
  t.addQuad({0, 0, 0}, {20, 0, 0}, {0, 0, 20}, floor);  // cross(halfV, halfU) = +Y
  scene::Material occluder = makeMaterial({0.5f, 0.3f, 0.2f, 1.0f}, 0.8f, 0.0f);
  occluder.doubleSided = 1u;
  t.addQuad({0.0f, 0.5f, 1.35f}, {0.6f, 0, 0}, {0, 0, 0.3f}, occluder);  // out of view; its spot shadow is in it

  scene::Scene& s = t.scene;
  s.samplers.push_back(scene::Sampler{scene::Sampler::Wrap::ClampToEdge, scene::Sampler::Wrap::ClampToEdge,
                                      scene::Sampler::Filter::Nearest, scene::Sampler::Filter::Nearest});
  scene::Texture tex;
  tex.name = "emissive checker";
  tex.width = tex.height = 2;
  tex.rgba8 = {0, 0, 0, 255, 255, 128, 0, 255, 0, 255, 255, 255, 255, 255, 255, 255};
  tex.srgb = true;
  tex.sampler = uint32_t(s.samplers.size() - 1);
  s.textures.push_back(tex);
  scene::Material textured = makeMaterial({0, 0, 0, 1}, 1.0f, 0.0f);
  textured.emissiveFactor = {6.0f, 6.0f, 6.0f};
  textured.emissiveTexture = 0;
  t.addQuad({-1.4f, 1.6f, -0.3f}, {0.5f, 0, 0}, {0, 0, -0.5f}, textured);  // faces -Y
  scene::Material plain = makeMaterial({0, 0, 0, 1}, 1.0f, 0.0f);
  plain.emissiveFactor = {2.0f, 3.0f, 1.0f};
  t.addQuad({1.3f, 1.6f, 0.4f}, {0.3f, 0, 0}, {0, 0, -0.3f}, plain);

  scene::PunctualLight spot;
  spot.type = scene::PunctualLight::Type::Spot;
  spot.position = {0.5f, 2.0f, 1.5f};
  spot.direction = glm::normalize(glm::vec3(-0.2f, -1.0f, -0.3f));
  spot.color = {1.0f, 0.8f, 0.6f};
  spot.intensity = 6.0f;
  spot.innerConeAngle = 0.2f;
  spot.outerConeAngle = 0.5f;
  s.punctualLights.push_back(spot);
  spot.position = {-1.5f, 1.2f, 1.0f};
  spot.direction = glm::normalize(glm::vec3(0.6f, -1.0f, -0.2f));
  spot.color = {0.4f, 0.6f, 1.0f};
  spot.intensity = 4.0f;
  spot.innerConeAngle = 0.0f;
  spot.outerConeAngle = 0.7f;
  spot.range = 5.0f;
  s.punctualLights.push_back(spot);
  scene::PunctualLight point;
  point.type = scene::PunctualLight::Type::Point;
  point.position = {1.5f, 0.8f, -1.5f};
  point.color = {1.0f, 0.5f, 0.5f};
  point.intensity = 1.5f;
  s.punctualLights.push_back(point);

  std::vector<glm::vec3> texels(16 * 8, glm::vec3(0.05f, 0.07f, 0.1f));
  for (uint32_t x = 4; x < 7; ++x) texels[2 * 16 + x] = glm::vec3(3.0f, 2.5f, 2.0f);  // a bright band up high
  s.environmentMap = std::make_shared<scene::EnvironmentMap>(16u, 8u, std::move(texels), "test sky");
  s.environmentVisible = false;
  scene::collectEmissiveTriangles(s);
  // Half the view at the emitters' height: 0.9 tan(0.45) = 0.43 m (z) and 0.58 m (x), and they
  // start at |x| = 0.9 m; at the occluder's, 0.97 m (z), and it starts at z = 1.05 m.
  s.cameras.push_back(lookAt({0.0f, 2.5f, 0.0f}, {0.0f, 0.0f, 0.0f}, 0.9f, {0.0f, 0.0f, -1.0f}));
  return s;
}

render::RendererSettings baseSettings() {
  render::RendererSettings rs;
  rs.width = kWidth;
  rs.height = kHeight;
  rs.accumulate = false;
  rs.indirect.bounces = 1;  // direct lighting only, in both modes
  rs.jitter = true;         // real time: R2 sub-pixel positions over the frames, as the reference's box filter
  return rs;
}

// Image means of the colour image over the four quadrants (each lit mostly by other lights),
// one sample per independent frame or batch.
struct QuadrantSamples {
  std::vector<double> q[4];
  void add(const ImageF& img) {
    double sum[4] = {0, 0, 0, 0};
    for (uint32_t y = 0; y < img.height; ++y)
      for (uint32_t x = 0; x < img.width; ++x) sum[(y * 2 / img.height) * 2 + x * 2 / img.width] += rgbMean(img.at(x, y));
    for (int i = 0; i < 4; ++i) q[i].push_back(sum[i] / (double(img.width) * img.height / 4.0));
  }
  MeanSe quadrant(int i) const { return meanSe(q[i]); }
};

// The reference path tracer (bounces 1: next-event estimation of every light from its full record,
// emissive texture included, with BRDF sampling by MIS): `batches` batches of `spp`, each batch
// an independent estimate (recovered from the running mean).
QuadrantSamples referenceSamples(const scene::Scene& s, uint32_t spp, uint32_t batches) {
  render::RendererSettings rs = baseSettings();
  rs.mode = render::RenderMode::Reference;
  render::Renderer r(gpuContext(), s, rs);
  render::FrameInput in;
  in.camera = in.prevCamera = s.cameras[0];
  QuadrantSamples out;
  ImageF previous;
  for (uint32_t b = 0; b < batches; ++b) {
    r.renderReference(in, spp);
    ImageF c = r.readback(Aov::Color);
    EXPECT_TRUE(allFinite(c));
    ImageF batch = c;
    if (b > 0) {
      for (size_t i = 0; i < c.rgba.size(); ++i) batch.rgba[i] = float(double(b + 1) * c.rgba[i] - double(b) * previous.rgba[i]);
    }
    out.add(batch);
    previous = c;
  }
  return out;
}

// Real time: `batches` batches of `frames` frames of a still camera; the sample is the mean image
// of a batch's frames. With reuse, each batch is a fresh renderer (temporal reuse correlates a
// renderer's frames); without it, one renderer's frames are already independent (each draws
// from its own frame index's random numbers), so the batches share it and skip the pipeline
// builds.
QuadrantSamples realtimeSamples(const scene::Scene& s, const render::RendererSettings& rs, uint32_t batches,
                                uint32_t frames, uint32_t firstFrame) {
  QuadrantSamples out;
  const bool framesIndependent = rs.direct.reuse == passes::ReuseMode::None;
  std::optional<render::Renderer> renderer;
  for (uint32_t b = 0; b < batches; ++b) {
    if (!renderer || !framesIndependent) renderer.emplace(gpuContext(), s, rs);
    render::Renderer& r = *renderer;
    render::FrameInput in;
    in.camera = in.prevCamera = s.cameras[0];
    ImageF mean(kWidth, kHeight);
    std::fill(mean.rgba.begin(), mean.rgba.end(), 0.0f);
    for (uint32_t f = 0; f < frames; ++f) {
      in.frameIndex = firstFrame + b * frames + f;
      r.render(in);
      const ImageF c = r.readback(Aov::Color);
      EXPECT_TRUE(allFinite(c));
      for (size_t i = 0; i < c.rgba.size(); ++i) mean.rgba[i] += c.rgba[i] / float(frames);
    }
    out.add(mean);
  }
  return out;
}

class PackedLights : public GpuTest {};

// Each mode's quadrant means against the reference's, within 4 combined standard errors (from
// the spread of the independent frames / batches of each): a false alarm rate of ~6e-5 per
// comparison. The test can see a target that is zero where f is not: the reference without the
// textured emitter's light must differ from the full one by more than 10 combined standard
// errors in some quadrant, so losing that emitter (a pHat that read its texture through the
// compact record's zero uv, or dropped textured emitters) fails it.
TEST_F(PackedLights, RisAndRestirOnCompactRecordsConvergeToTheReference) {
  const scene::Scene s = packedLightScene();
  ASSERT_EQ(s.emissiveTriangles.size(), 4u);
  const QuadrantSamples reference = referenceSamples(s, 16, 12);
  {
    scene::Scene dark = packedLightScene();
    dark.materials[2].emissiveFactor = glm::vec3(0.0f);  // the textured emitter
    scene::collectEmissiveTriangles(dark);
    ASSERT_EQ(dark.emissiveTriangles.size(), 2u);
    const QuadrantSamples without = referenceSamples(dark, 16, 8);
    double largest = 0.0;
    for (int q = 0; q < 4; ++q) {
      const MeanSe a = reference.quadrant(q), b = without.quadrant(q);
      std::cout << fmt::format("reference: quadrant {}: {:.5f} +- {:.5f}, without the textured emitter {:.5f}\n", q,
                               a.mean, a.se, b.mean);
      largest = std::max(largest, (a.mean - b.mean) / std::hypot(a.se, b.se));
    }
    EXPECT_GT(largest, 10.0) << "the textured emitter's light is not resolved by the tolerance";
  }

  struct Mode {
    const char* name;
    passes::DirectMode mode;
    passes::ReuseMode reuse;
    passes::LightTiles tiles;
    uint32_t batches, frames;
  };
  const Mode modes[] = {
      {"ris", passes::DirectMode::Ris, passes::ReuseMode::None, passes::LightTiles::Off, 48, 1},
      {"ris with light tiles", passes::DirectMode::Ris, passes::ReuseMode::None, passes::LightTiles::On, 48, 1},
      {"restir spatiotemporal unbiased", passes::DirectMode::Restir, passes::ReuseMode::Spatiotemporal,
       passes::LightTiles::Off, 8, 8},
  };
  for (const Mode& m : modes) {
    render::RendererSettings rs = baseSettings();
    rs.direct.mode = m.mode;
    rs.direct.reuse = m.reuse;
    rs.direct.bias = passes::BiasMode::Unbiased;
    rs.direct.lightTiles = m.tiles;
    if (m.tiles == passes::LightTiles::On) {
      rs.direct.lightTileCount = 4;  // 4 x 64 entries: several tiles over the 32 x 24 image's 8 x 8 blocks
      rs.direct.lightTileSize = 64;
    }
    const QuadrantSamples got = realtimeSamples(s, rs, m.batches, m.frames, 1000);
    for (int q = 0; q < 4; ++q) {
      const MeanSe a = got.quadrant(q), b = reference.quadrant(q);
      const double se = std::hypot(a.se, b.se);
      std::cout << fmt::format("{}: quadrant {}: {:.5f} +- {:.5f}, reference {:.5f} +- {:.5f}, ratio {:.4f}\n", m.name, q,
                               a.mean, a.se, b.mean, b.se, a.mean / b.mean);
      EXPECT_LT(std::abs(a.mean - b.mean), 4.0 * se) << m.name << " quadrant " << q;
      EXPECT_GT(b.mean, 0.0);
    }
  }
}

}  // namespace
}  // namespace restir::test
