// Shared glTF sample scenes through the G-buffer: TextureCoordinateTest's UV orientation and
// AlphaBlendModeTest's MASK cutoffs. Skipped when the shared scenes are absent.
#include <array>

#include "common/test_paths.h"
#include "gpu_test_util.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

using render::GBufferTarget;

struct Frame {
  ImageF albedo, emission;
};

Frame renderScene(vk::Context& ctx, const scene::Scene& s, const scene::Camera& cam, uint32_t w, uint32_t h) {
  render::RendererSettings settings;
  settings.width = w;
  settings.height = h;
  settings.direct.mode = passes::DirectMode::Preview;
  render::Renderer r(ctx, s, settings);
  render::FrameInput in;
  in.camera = in.prevCamera = cam;
  r.render(in);
  return {r.readbackTarget(GBufferTarget::Albedo), r.readbackTarget(GBufferTarget::Emission)};
}

int materialAt(const Frame& f, uint32_t x, uint32_t y) { return int(f.emission.at(x, y)[3]) - 1; }

class GltfScenes : public GpuTest {};

// Each of the four quads maps a different quarter of one texture whose outer corners carry a
// dark checker pattern; with the right orientation (glTF uv (0,0) = top-left of the image)
// the darkest corner of each quad on screen is its outer corner.
TEST_F(GltfScenes, TextureCoordinateTestOrientation) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  scene::Scene s = scene::loadScene((dir / "TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb").string());
  const uint32_t W = 128, H = 128;
  Frame f = renderScene(ctx(), s, scene::framingCamera(s.bounds()), W, H);
  // Materials (file order): 1 BottomLeft, 2 BottomRight, 3 TopLeft, 4 TopRight.
  struct Quad {
    int material;
    int outerX, outerY;  // outer corner: 0 = left/top, 1 = right/bottom
  };
  const Quad quads[] = {{3, 0, 0}, {4, 1, 0}, {1, 0, 1}, {2, 1, 1}};
  for (const Quad& q : quads) {
    uint32_t x0 = W, y0 = H, x1 = 0, y1 = 0;
    for (uint32_t y = 0; y < H; ++y) {
      for (uint32_t x = 0; x < W; ++x) {
        if (materialAt(f, x, y) != q.material) continue;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
    ASSERT_LT(x0, x1) << "material " << q.material << " not visible";
    // Mean luminance of the albedo in each corner window (a quarter of the quad's extent).
    // Measured: the outer corner is about 0.81x the next darkest (an inner corner with small
    // marks); a flipped axis would move the minimum to another corner.
    const uint32_t wx = (x1 - x0 + 1) / 4, wy = (y1 - y0 + 1) / 4;
    std::array<std::array<double, 2>, 2> mean{};
    for (int cy = 0; cy < 2; ++cy) {
      for (int cx = 0; cx < 2; ++cx) {
        const uint32_t sx = cx ? x1 + 1 - wx : x0, sy = cy ? y1 + 1 - wy : y0;
        double sum = 0.0;
        for (uint32_t y = sy; y < sy + wy; ++y) {
          for (uint32_t x = sx; x < sx + wx; ++x) {
            const float* a = f.albedo.at(x, y);
            sum += 0.2126 * a[0] + 0.7152 * a[1] + 0.0722 * a[2];
          }
        }
        mean[size_t(cy)][size_t(cx)] = sum / double(wx * wy);
      }
    }
    const double outer = mean[size_t(q.outerY)][size_t(q.outerX)];
    for (int cy = 0; cy < 2; ++cy) {
      for (int cx = 0; cx < 2; ++cx) {
        if (cx == q.outerX && cy == q.outerY) continue;
        EXPECT_LT(outer, 0.9 * mean[size_t(cy)][size_t(cx)])
            << "material " << q.material << ": the outer corner should be the darkest (checker marks)";
      }
    }
  }
}

// MASK: every visible pixel of a MASK material has alpha >= its cutoff (the rest was cut by
// the any-hit shader), higher cutoffs cut more, and the OPAQUE quad with the same texture
// shows the low-alpha texels that MASK removes.
TEST_F(GltfScenes, AlphaBlendModeTestMaskCutoff) {
  RESTIR_REQUIRE_SHARED_SCENES(dir);
  scene::Scene s = scene::loadScene((dir / "AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb").string());
  const scene::Bounds b = s.bounds();
  const glm::vec3 c = b.center();
  const scene::Camera cam = lookAt(c + glm::vec3(0.0f, 0.0f, 0.75f * b.extent().x), c, glm::radians(45.0f));
  const uint32_t W = 256, H = 128;
  Frame f = renderScene(ctx(), s, cam, W, H);
  // Materials: 2 MatCutoff25 (0.25), 3 MatCutoff75 (0.75), 4 MatCutoffDefault (0.5), 5 MatOpaque.
  const std::array<std::pair<int, float>, 3> masks = {{{2, 0.25f}, {3, 0.75f}, {4, 0.5f}}};
  std::array<int, 6> visible{};
  float opaqueMinAlpha = 1.0f;
  for (uint32_t y = 0; y < H; ++y) {
    for (uint32_t x = 0; x < W; ++x) {
      const int m = materialAt(f, x, y);
      if (m < 0 || m > 5) continue;
      ++visible[size_t(m)];
      const float alpha = f.albedo.at(x, y)[3];
      for (const auto& [mat, cutoff] : masks) {
        if (m == mat) {
          EXPECT_GE(alpha, cutoff - 1e-3f) << "material " << m << " at " << x << "," << y;
        }
      }
      if (m == 5) opaqueMinAlpha = std::min(opaqueMinAlpha, alpha);
    }
  }
  EXPECT_GT(visible[5], 100);
  EXPECT_LT(opaqueMinAlpha, 0.25f) << "the texture should have texels that MASK cuts";
  EXPECT_GT(visible[2], visible[4]) << "cutoff 0.25 keeps more than 0.5";
  EXPECT_GT(visible[4], visible[3]) << "cutoff 0.5 keeps more than 0.75";
  EXPECT_GT(visible[3], 20);
}

}  // namespace
}  // namespace restir::test
