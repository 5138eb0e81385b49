// Motion vectors: for a known camera translation + rotation and for a moving instance, every
// pixel's motion points to where its surface point was in the previous frame, within 0.01 px.
#include "gpu_test_util.h"

namespace restir::test {
namespace {

using render::GBufferTarget;

constexpr uint32_t kW = 80, kH = 60;
const glm::dvec2 kRes(kW, kH);

class MotionVectors : public GpuTest {};

TEST_F(MotionVectors, CameraTranslationAndRotation) {
  TestScene t;
  t.addQuad({0, 0, 0}, {100, 0, 0}, {0, -100, 0}, makeMaterial({1, 1, 1, 1}, 1, 0));
  const scene::Camera prev = lookAt({0.3f, -0.2f, 4.0f}, {0.1f, 0.05f, 0.0f}, glm::radians(45.0f));
  // Translated and rotated (yaw, pitch and a roll through `up`).
  const scene::Camera cur = lookAt({-0.4f, 0.25f, 4.6f}, {0.4f, -0.3f, 0.0f}, glm::radians(45.0f),
                                   glm::normalize(glm::vec3(0.1f, 1.0f, 0.0f)));
  render::RendererSettings settings;
  settings.width = kW;
  settings.height = kH;
  render::Renderer r(ctx(), t.scene, settings);
  render::FrameInput in;
  in.camera = cur;
  in.prevCamera = prev;
  in.frameIndex = 1;
  r.render(in);
  ImageF motion = r.readbackTarget(GBufferTarget::Motion);
  DCamera dcur(cur, kW, kH), dprev(prev, kW, kH);
  double maxError = 0.0, maxMotion = 0.0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      glm::dvec2 pixel(x + 0.5, y + 0.5);
      glm::dvec3 hit;
      ASSERT_TRUE(intersectPlane(dcur.position, dcur.ray(pixel, kRes), {0, 0, 1}, 0.0, hit));
      glm::dvec2 expected = dprev.project(hit, kRes) - pixel;
      const float* m = motion.at(x, y);
      maxError = std::max({maxError, std::abs(m[0] - expected.x), std::abs(m[1] - expected.y)});
      maxMotion = std::max(maxMotion, glm::length(expected));
    }
  }
  EXPECT_LT(maxError, 0.01) << "largest motion-vector error (pixels)";
  EXPECT_GT(maxMotion, 5.0) << "the motion must be large enough to matter";
}

// A linearly moving quad over a static backdrop: its motion is where it was in the frame
// rendered before (one frame back on the first frame), the backdrop's is zero. A paused
// animation (the same time again, as the viewer renders it) has no motion, and a jump of two
// frames moves by two velocities.
TEST_F(MotionVectors, MovingInstance) {
  TestScene t;
  t.addQuad({0, 0, -1}, {100, 0, 0}, {0, -100, 0}, makeMaterial({1, 1, 1, 1}, 1, 0));  // static backdrop
  const uint32_t mover = t.addQuad({0, 0, 0}, {0.8f, 0, 0}, {0, -0.8f, 0}, makeMaterial({1, 0, 0, 1}, 1, 0));
  const glm::dvec3 velocity(0.12, -0.07, 0.05);  // world units per frame
  t.scene.instances[mover].motion.type = scene::InstanceMotion::Type::Linear;
  t.scene.instances[mover].motion.velocity = glm::vec3(velocity);
  const scene::Camera cam = lookAt({0, 0, 5}, {0, 0, 0}, glm::radians(45.0f));
  render::RendererSettings settings;
  settings.width = kW;
  settings.height = kH;
  render::Renderer r(ctx(), t.scene, settings);
  DCamera dc(cam, kW, kH);
  // Renders animation time `time` and checks the mover's motion against `framesMoved` velocities.
  auto check = [&](float time, double framesMoved) {
    render::FrameInput in;
    in.camera = cam;
    in.prevCamera = cam;
    in.frame = time;
    in.frameIndex = uint32_t(time);
    r.render(in);
    ImageF motion = r.readbackTarget(GBufferTarget::Motion);
    ImageF position = r.readbackTarget(GBufferTarget::Position);
    int moving = 0, still = 0;
    double maxError = 0.0;
    for (uint32_t y = 0; y < kH; ++y) {
      for (uint32_t x = 0; x < kW; ++x) {
        glm::dvec2 pixel(x + 0.5, y + 0.5);
        const float* m = motion.at(x, y);
        const float* p = position.at(x, y);
        const glm::dvec3 hit(p[0], p[1], p[2]);
        const bool onMover = uint32_t(m[2]) == mover;
        glm::dvec2 expected = onMover ? dc.project(hit - framesMoved * velocity, kRes) - pixel : glm::dvec2(0.0);
        (onMover ? moving : still)++;
        maxError = std::max({maxError, std::abs(m[0] - expected.x), std::abs(m[1] - expected.y)});
      }
    }
    EXPECT_LT(maxError, 0.01) << "largest motion-vector error (pixels) at time " << time;
    EXPECT_GT(moving, 100);
    EXPECT_GT(still, 100);
  };
  check(3.0f, 1.0);  // the quad is at 3 v now; before the first frame, one frame back: 2 v
  check(3.0f, 0.0);  // paused: it was where it is
  check(5.0f, 2.0);  // a jump from 3 v to 5 v
}

}  // namespace
}  // namespace restir::test
