// Denoisers (src/passes/denoise): error against converged references at equal frame count, no
// leaking across depth and normal edges, temporal stability of SVGF with a still camera, and no
// ghosting where a moving quad uncovers the plane behind it. Each test prints its numbers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "common/test_paths.h"
#include "core/metrics.h"
#include "gpu_test_util.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

using passes::DenoiseMode;
using render::GBufferTarget;
using render::Aov;

render::RendererSettings settingsFor(uint32_t w, uint32_t h, DenoiseMode mode) {
  render::RendererSettings s;
  s.width = w;
  s.height = h;
  s.denoise.mode = mode;
  return s;
}

// Frame f of a still camera (animation time 0).
void renderStill(render::Renderer& r, const scene::Camera& camera, uint32_t frameIndex) {
  render::FrameInput in;
  in.camera = camera;
  in.prevCamera = camera;
  in.frameIndex = frameIndex;
  r.render(in);
}

// `frames` frames of a still camera with a fresh Renderer; returns `aov` of the last one.
ImageF renderFrames(const scene::Scene& scene, const scene::Camera& camera, const render::RendererSettings& s,
                    uint32_t frames, Aov aov = Aov::Color) {
  render::Renderer r(gpuContext(), scene, s);
  for (uint32_t f = 0; f < frames; ++f) renderStill(r, camera, f);
  return r.readback(aov);
}

scene::Scene withoutMotion(scene::Scene scene) {
  for (auto& inst : scene.instances) inst.motion = scene::InstanceMotion{};
  return scene;
}

scene::Camera sceneCamera(const scene::Scene& scene) {
  return scene.cameras.empty() ? scene::framingCamera(scene.bounds()) : scene.cameras.front();
}

// ---- Error against a converged reference ------------------------------------------------------

struct QualityResult {
  double noisy1, bilateral1, noisyK, svgfK;
};

// relMSE of the colour against `referenceFrames` accumulated frames: noisy and bilateral at
// frame 1, noisy and SVGF at frame k (SVGF needs a few frames of history).
QualityResult measureQuality(const scene::Scene& scene, uint32_t w, uint32_t h, uint32_t k, uint32_t referenceFrames) {
  const scene::Camera camera = sceneCamera(scene);
  render::RendererSettings ref = settingsFor(w, h, DenoiseMode::None);
  ref.accumulate = true;
  const ImageF reference = renderFrames(scene, camera, ref, referenceFrames);
  QualityResult q{};
  q.noisy1 = compareImages(renderFrames(scene, camera, settingsFor(w, h, DenoiseMode::None), 1), reference).relMse;
  q.bilateral1 =
      compareImages(renderFrames(scene, camera, settingsFor(w, h, DenoiseMode::Bilateral), 1), reference).relMse;
  q.noisyK = compareImages(renderFrames(scene, camera, settingsFor(w, h, DenoiseMode::None), k), reference).relMse;
  q.svgfK = compareImages(renderFrames(scene, camera, settingsFor(w, h, DenoiseMode::Svgf), k), reference).relMse;
  std::printf("relMSE vs %u-frame reference: noisy@1 %.4f bilateral@1 %.4f | noisy@%u %.4f svgf@%u %.4f\n",
              referenceFrames, q.noisy1, q.bilateral1, k, q.noisyK, k, q.svgfK);
  return q;
}

class Denoise : public GpuTest {};

// Margins: bilateral at most 0.7x the noisy relMSE at frame 1; SVGF at frame 8 at most 0.5x the
// noisy relMSE at frame 8 and below bilateral's at frame 1.
void expectQualityOrdering(const QualityResult& q) {
  EXPECT_LT(q.bilateral1, 0.7 * q.noisy1);
  EXPECT_LT(q.svgfK, 0.5 * q.noisyK);
  EXPECT_LT(q.svgfK, q.bilateral1);
}

TEST_F(Denoise, ErrorOrderingDefaultScene) {
  // The orbiting sphere is stopped so that the reference can accumulate.
  const scene::Scene scene = withoutMotion(scene::loadScene("builtin:default"));
  expectQualityOrdering(measureQuality(scene, 64, 36, /*k=*/8, /*referenceFrames=*/256));
}

TEST_F(Denoise, ErrorOrderingManyLightsRoom) {
  RESTIR_REQUIRE_SHARED_SCENES(scenes);
  const auto path = scenes / "AnalyticLightTests/ManyLightsRoom/ManyLightsRoom.gltf";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const scene::Scene scene = withoutMotion(scene::loadScene(path.string()));
  expectQualityOrdering(measureQuality(scene, 64, 36, /*k=*/8, /*referenceFrames=*/256));
}

// ---- Edges ------------------------------------------------------------------------------------

// Point lights on a square grid (several lights make the lighting noisy).
void addLightGrid(scene::Scene& scene, glm::vec3 centre, glm::vec3 halfU, glm::vec3 halfV, float intensity) {
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 4; ++i) {
      scene::PunctualLight light;
      light.position = centre + halfU * (float(i) / 1.5f - 1.0f) + halfV * (float(j) / 1.5f - 1.0f);
      light.intensity = intensity / 16.0f;
      scene.punctualLights.push_back(light);
    }
  }
}

constexpr uint32_t kEdgeW = 64, kEdgeH = 48;

struct EdgeLeak {
  double leak;        // mean (filtered - reference) on the dark side near the edge / the step
  double brightLoss;  // mean (reference - filtered) on the bright side near the edge / the step
  int darkPixels, brightPixels;
};

// Compares lighting (no emission) with the reference on the pixels of instance `dark` within
// `radius` pixels (Chebyshev) of a pixel of instance `bright`, and vice versa.
EdgeLeak measureLeak(const ImageF& filtered, const ImageF& reference, const ImageF& motion, uint32_t bright,
                     uint32_t dark, int radius) {
  auto instanceAt = [&](int x, int y) { return int(motion.at(uint32_t(x), uint32_t(y))[2]); };
  auto lum = [](const ImageF& im, int x, int y) {
    const float* p = im.at(uint32_t(x), uint32_t(y));
    return (double(p[0]) + p[1] + p[2]) / 3.0;
  };
  double brightMean = 0.0, darkMean = 0.0;
  int nb = 0, nd = 0;
  for (int y = 0; y < int(kEdgeH); ++y) {
    for (int x = 0; x < int(kEdgeW); ++x) {
      if (instanceAt(x, y) == int(bright)) brightMean += lum(reference, x, y), ++nb;
      if (instanceAt(x, y) == int(dark)) darkMean += lum(reference, x, y), ++nd;
    }
  }
  const double step = brightMean / std::max(nb, 1) - darkMean / std::max(nd, 1);
  EdgeLeak e{};
  double leakSum = 0.0, lossSum = 0.0;
  for (int y = 0; y < int(kEdgeH); ++y) {
    for (int x = 0; x < int(kEdgeW); ++x) {
      const int self = instanceAt(x, y);
      if (self != int(bright) && self != int(dark)) continue;
      const int other = self == int(bright) ? int(dark) : int(bright);
      bool near = false;
      for (int dy = -radius; dy <= radius && !near; ++dy) {
        for (int dx = -radius; dx <= radius && !near; ++dx) {
          const int qx = x + dx, qy = y + dy;
          near = qx >= 0 && qy >= 0 && qx < int(kEdgeW) && qy < int(kEdgeH) && instanceAt(qx, qy) == other;
        }
      }
      if (!near) continue;
      const double diff = lum(filtered, x, y) - lum(reference, x, y);
      if (self == int(dark)) leakSum += diff, ++e.darkPixels;
      else lossSum -= diff, ++e.brightPixels;
    }
  }
  e.leak = leakSum / std::max(e.darkPixels, 1) / step;
  e.brightLoss = lossSum / std::max(e.brightPixels, 1) / step;
  return e;
}

struct EdgeScene {
  TestScene t;
  scene::Camera camera;
  uint32_t bright = 0, dark = 0;
};

// A bright-lit plane in front of a dark one (the back plane lies in the front plane's shadow).
EdgeScene depthEdgeScene() {
  EdgeScene e;
  const scene::Material white = makeMaterial({0.8f, 0.8f, 0.8f, 1}, 1, 0);
  e.bright = e.t.addQuad({-1.5f, 0, 0}, {1.5f, 0, 0}, {0, -2.0f, 0}, white);
  e.dark = e.t.addQuad({0, 0, -2}, {20, 0, 0}, {0, -20, 0}, white);
  addLightGrid(e.t.scene, {-1.5f, 2.0f, 0.6f}, {0.3f, 0, 0}, {0, 0, 0.2f}, 6.0f);
  e.camera = lookAt({0, 0, 4}, {0, 0, 0}, glm::radians(40.0f));
  return e;
}

// A crease: a wall lit head-on and a floor the same lights graze (about 25x darker).
EdgeScene creaseScene() {
  EdgeScene e;
  const scene::Material white = makeMaterial({0.8f, 0.8f, 0.8f, 1}, 1, 0);
  e.bright = e.t.addQuad({0, 1, -2}, {4, 0, 0}, {0, -3, 0}, white);  // wall z = -2
  e.dark = e.t.addQuad({0, -1, 1}, {4, 0, 0}, {0, 0, 3}, white);     // floor y = -1
  addLightGrid(e.t.scene, {0, -0.8f, 3}, {0.5f, 0, 0}, {0, 0, 0.5f}, 200.0f);
  e.camera = lookAt({0, 1, 3}, {0, -1, -2}, glm::radians(40.0f));
  return e;
}

void checkEdge(const EdgeScene& e, const char* name) {
  render::RendererSettings ref = settingsFor(kEdgeW, kEdgeH, DenoiseMode::None);
  ref.accumulate = true;
  const ImageF reference = renderFrames(e.t.scene, e.camera, ref, 64, Aov::Color);
  const ImageF motionTarget = [&] {
    render::Renderer r(gpuContext(), e.t.scene, ref);
    renderStill(r, e.camera, 0);
    return r.readbackTarget(GBufferTarget::Motion);
  }();
  struct Case {
    const char* label;
    render::RendererSettings settings;
    uint32_t frames;
    int radius;  // the filter's reach: bilateral radius 3; SVGF's 7x7 variance estimate reaches 3 px + 1
  };
  render::RendererSettings blur = settingsFor(kEdgeW, kEdgeH, DenoiseMode::Bilateral);
  blur.denoise.bilateral.normalPower = 0.0f;  // no edge stopping: the control that must leak
  blur.denoise.bilateral.sigmaPosition = 1e3f;
  const Case cases[] = {
      {"bilateral", settingsFor(kEdgeW, kEdgeH, DenoiseMode::Bilateral), 1, 3},
      {"svgf", settingsFor(kEdgeW, kEdgeH, DenoiseMode::Svgf), 8, 4},
      {"plain blur (control)", blur, 1, 3},
  };
  // The noisy input's own deviation from the reference (noise, and ReSTIR's bias at frame 1)
  // is subtracted: what remains is what the filter moved across the edge.
  for (const Case& c : cases) {
    const ImageF filtered = renderFrames(e.t.scene, e.camera, c.settings, c.frames, Aov::Color);
    const ImageF noisy = renderFrames(e.t.scene, e.camera, settingsFor(kEdgeW, kEdgeH, DenoiseMode::None), c.frames);
    const EdgeLeak f = measureLeak(filtered, reference, motionTarget, e.bright, e.dark, c.radius);
    const EdgeLeak n = measureLeak(noisy, reference, motionTarget, e.bright, e.dark, c.radius);
    const double leak = f.leak - n.leak, loss = f.brightLoss - n.brightLoss;
    std::printf("%s, %s (frame %u): leak %.4f of the step (%d px), bright-side loss %.4f (%d px)\n", name, c.label,
                c.frames, leak, f.darkPixels, loss, f.brightPixels);
    ASSERT_GT(f.darkPixels, 20);
    ASSERT_GT(f.brightPixels, 20);
    if (std::string(c.label).find("control") != std::string::npos) {
      EXPECT_GT(leak, 0.05) << "the metric must detect a filter without edge stopping";
      EXPECT_GT(loss, 0.05) << "the metric must detect a filter without edge stopping";
    } else {
      // One-sided: leaking brightens the dark side and darkens the bright side; the opposite
      // sign is the noise of the one-frame comparison image.
      EXPECT_LT(leak, 0.03) << c.label;
      EXPECT_LT(loss, 0.03) << c.label;
    }
  }
}

TEST_F(Denoise, NoLeakAcrossDepthEdge) { checkEdge(depthEdgeScene(), "depth edge"); }
TEST_F(Denoise, NoLeakAcrossCrease) { checkEdge(creaseScene(), "crease"); }

// ---- Temporal stability -----------------------------------------------------------------------

// Mean over pixels and RGB of |frame t - frame t-1|, averaged over frames first+1 .. last.
double meanFrameDifference(const scene::Scene& scene, const scene::Camera& camera, const render::RendererSettings& s,
                           uint32_t first, uint32_t last) {
  render::Renderer r(gpuContext(), scene, s);
  ImageF prev;
  double sum = 0.0;
  int count = 0;
  for (uint32_t f = 0; f <= last; ++f) {
    renderStill(r, camera, f);
    if (f < first) continue;
    ImageF cur = r.readback(Aov::Color);
    if (f > first) {
      double d = 0.0;
      for (size_t p = 0; p < size_t(cur.width) * cur.height; ++p) {
        for (int c = 0; c < 3; ++c) d += std::abs(double(cur.rgba[p * 4 + size_t(c)]) - prev.rgba[p * 4 + size_t(c)]);
      }
      sum += d / (3.0 * cur.width * cur.height);
      ++count;
    }
    prev = std::move(cur);
  }
  return sum / count;
}

// Still camera, frames 8..16: SVGF's mean frame-to-frame change is below 0.3x the input's.
TEST_F(Denoise, SvgfIsTemporallyStable) {
  const scene::Scene scene = withoutMotion(scene::loadScene("builtin:default"));
  const scene::Camera camera = sceneCamera(scene);
  const double noisy = meanFrameDifference(scene, camera, settingsFor(64, 36, DenoiseMode::None), 8, 16);
  const double svgf = meanFrameDifference(scene, camera, settingsFor(64, 36, DenoiseMode::Svgf), 8, 16);
  std::printf("mean frame-to-frame difference: noisy %.5f svgf %.5f (ratio %.3f)\n", noisy, svgf, svgf / noisy);
  EXPECT_GT(noisy, 0.0);
  EXPECT_LT(svgf, 0.3 * noisy);
}

// ---- Disocclusion -----------------------------------------------------------------------------

// A green quad moves across a white plane, lit by one point light at the camera (no visible
// shadows, so what differs is history). After 9 frames, the plane pixels it covered 1-4 frames
// ago are compared with a converged render of the last frame (the quad static there, 64 frames
// accumulated): the mean signed error (a ghost of the brighter, green quad is positive in green)
// must be below 5 % of the plane's mean and the mean absolute error below 15 % (one-frame history
// is still noisy where indirect light is on).
TEST_F(Denoise, SvgfDoesNotGhostBehindMovingQuad) {
  const MovingQuadScene m = movingQuadScene();
  const uint32_t w = 64, h = 48, frames = 9;
  render::Renderer svgf(gpuContext(), m.t.scene, settingsFor(w, h, DenoiseMode::Svgf));
  std::vector<ImageF> coverage;
  for (uint32_t f = 0; f < frames; ++f) {
    render::FrameInput in;
    in.camera = in.prevCamera = m.camera;
    in.frame = float(f);
    in.frameIndex = f;
    svgf.render(in);
    coverage.push_back(svgf.readbackTarget(GBufferTarget::Motion));
  }
  render::RendererSettings ref = settingsFor(w, h, DenoiseMode::None);
  ref.accumulate = true;
  const ImageF truth = renderFrames(m.frozenAt(frames - 1), m.camera, ref, 64, Aov::Color);
  const DisocclusionError e = disocclusionError(m, coverage, svgf.readback(Aov::Color), truth);
  std::printf("disocclusion: %d uncovered px, mean signed error (green) %.4f, mean absolute error %.4f of the "
              "plane's mean\n", e.uncovered, e.signedGreen, e.absolute);
  ASSERT_GT(e.uncovered, 20);
  EXPECT_LT(std::abs(e.signedGreen), 0.05);
  EXPECT_LT(e.absolute, 0.15);
}

// The fraction of pixels with a surface whose SVGF history is longer than one frame.
double historyFraction(const render::Renderer& r) {
  const ImageF v = r.readbackImage(r.svgfPass()->varianceImage());
  const ImageF pos = r.readbackTarget(GBufferTarget::Position);
  int surface = 0, history = 0;
  for (uint32_t y = 0; y < v.height; ++y) {
    for (uint32_t x = 0; x < v.width; ++x) {
      if (pos.at(x, y)[3] <= 0.0f) continue;
      ++surface;
      history += v.at(x, y)[1] > 1.5f ? 1 : 0;
    }
  }
  return double(history) / std::max(surface, 1);
}

// A camera turn beyond cutAngleDegrees (30) drops all history; a small step (well below the cut
// distance) keeps most of it; Renderer::resetHistory drops it without a camera change.
TEST_F(Denoise, SvgfHistoryResetsOnCameraCut) {
  const scene::Scene scene = withoutMotion(scene::loadScene("builtin:default"));
  const scene::Camera a = sceneCamera(scene);
  render::Renderer r(ctx(), scene, settingsFor(48, 32, DenoiseMode::Svgf));
  for (uint32_t f = 0; f < 4; ++f) renderStill(r, a, f);
  EXPECT_GT(historyFraction(r), 0.9);

  scene::Camera step = a;
  step.position += 0.002f * glm::length(scene.bounds().extent()) * glm::normalize(a.up);
  render::FrameInput in;
  in.camera = step;
  in.prevCamera = a;
  in.frameIndex = 4;
  r.render(in);
  EXPECT_GT(historyFraction(r), 0.8) << "a small camera step is not a cut";

  scene::Camera turned = step;
  const glm::vec3 right = glm::normalize(glm::cross(step.forward, step.up));
  turned.forward = glm::normalize(step.forward * std::cos(0.7f) + right * std::sin(0.7f));  // 40 degrees
  in.camera = turned;
  in.prevCamera = step;
  in.frameIndex = 5;
  r.render(in);
  EXPECT_EQ(historyFraction(r), 0.0) << "a 40 degree turn is a cut";

  renderStill(r, turned, 6);
  EXPECT_GT(historyFraction(r), 0.9);
  r.resetHistory();
  renderStill(r, turned, 7);
  EXPECT_EQ(historyFraction(r), 0.0) << "Renderer::resetHistory";
}

}  // namespace
}  // namespace restir::test
