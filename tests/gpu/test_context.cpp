// The Vulkan context: a ray-tracing device is found, the validation counter catches a planted
// error, and the built-in default scene renders with no validation errors.
#include "gpu_test_util.h"
#include "scene/loader.h"

namespace restir::test {
namespace {

TEST(VulkanContext, ListsAtLeastOneUsableDevice) {
  auto devices = vk::listDevices();
  ASSERT_FALSE(devices.empty());
  bool usable = false;
  for (const auto& d : devices) usable = usable || d.usable;
  EXPECT_TRUE(usable);
}

TEST(VulkanContext, ValidationCounterCatchesPlantedError) {
  vk::ContextOptions options;
  options.validation = true;
  options.printValidationMessages = false;
  vk::Context ctx(options);
  ASSERT_EQ(ctx.validationErrorCount(), 0u);
  // Planted error: anisotropic filtering far above the device limit
  // (VUID-VkSamplerCreateInfo-anisotropyEnable-01071, or -01070 without the feature).
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.anisotropyEnable = VK_TRUE;
  info.maxAnisotropy = ctx.properties().limits.maxSamplerAnisotropy * 64.0f + 1000.0f;
  VkSampler sampler = VK_NULL_HANDLE;
  vkCreateSampler(ctx.device(), &info, nullptr, &sampler);
  EXPECT_GE(ctx.validationErrorCount(), 1u);
  if (sampler) vkDestroySampler(ctx.device(), sampler, nullptr);
}

TEST(VulkanContext, UnknownDeviceIsAnError) {
  vk::ContextOptions options;
  options.device = "no-such-gpu-xyz";
  try {
    vk::Context ctx(options);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-gpu-xyz"), std::string::npos);
    EXPECT_EQ(e.exitCode(), 2);
  }
}

class DefaultScene : public GpuTest {};

// builtin:default over a few frames: surfaces everywhere the room is, its moving object has
// non-zero motion, and nothing reports a validation error.
TEST_F(DefaultScene, RendersFramesWithMovingObject) {
  scene::Scene s = scene::loadScene("builtin:default");
  ASSERT_FALSE(s.cameras.empty());
  render::RendererSettings settings;
  settings.width = 96;
  settings.height = 64;
  settings.jitter = true;
  render::Renderer r(ctx(), s, settings);
  for (uint32_t f = 0; f < 3; ++f) {
    render::FrameInput in;
    in.camera = in.prevCamera = s.cameras.front();
    in.frame = float(f);
    in.frameIndex = f;
    r.render(in);
  }
  ImageF pos = r.readbackTarget(render::GBufferTarget::Position);
  ImageF motion = r.readbackTarget(render::GBufferTarget::Motion);
  size_t hits = 0, movingPixels = 0;
  for (uint32_t y = 0; y < settings.height; ++y) {
    for (uint32_t x = 0; x < settings.width; ++x) {
      const float* m = motion.at(x, y);
      if (pos.at(x, y)[3] <= 0.0f) continue;
      ++hits;
      const auto& inst = s.instances.at(size_t(m[2]));  // every default-scene mesh has triangles
      const float len = std::hypot(m[0], m[1]);
      if (inst.motion.type == scene::InstanceMotion::Type::None) {
        // Still camera: the jittered sample reprojects onto itself.
        ASSERT_LT(len, 1e-3f) << "static surface with motion at " << x << "," << y;
      } else if (len > 0.05f) {
        ++movingPixels;
      }
    }
  }
  EXPECT_GT(hits, size_t(settings.width) * settings.height * 9 / 10) << "the room should fill the view";
  EXPECT_GT(movingPixels, 0u) << "the moving object should have motion vectors";
  auto timings = r.timings();
  ASSERT_FALSE(timings.empty());
  bool hasGbuffer = false;
  for (const auto& t : timings) hasGbuffer = hasGbuffer || (t.name == "gbuffer" && t.milliseconds.size() == 3);
  EXPECT_TRUE(hasGbuffer);
}

}  // namespace
}  // namespace restir::test
