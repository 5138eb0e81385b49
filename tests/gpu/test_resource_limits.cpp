// Device resources that cannot exist (issue 14): a buffer larger than every GPU memory heap and
// an image wider than the device allows fail with one line naming the resource, before the
// driver sees the request (so the validation layer sees no invalid call either), and the
// per-pass timing history keeps a bounded number of frames.
#include <string>

#include "gpu_test_util.h"
#include "render/gpu_timer.h"
#include "vk/resources.h"

namespace restir::test {
namespace {

class ResourceLimits : public GpuTest {};

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    EXPECT_EQ(e.exitCode(), 1);
    return e.what();
  }
  ADD_FAILURE() << "no restir::Error thrown";
  return {};
}

TEST_F(ResourceLimits, BufferLargerThanTheMemoryHeapNamesItself) {
  VkDeviceSize largest = 0;
  const VkPhysicalDeviceMemoryProperties& memory = ctx().memoryProperties();
  for (uint32_t i = 0; i < memory.memoryHeapCount; ++i) largest = std::max(largest, memory.memoryHeaps[i].size);
  const std::string message = errorOf([&] {
    vk::Buffer buffer(ctx(), largest * 2, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::DeviceLocal,
                      "absurd test buffer");
  });
  EXPECT_EQ(message.rfind("absurd test buffer: ", 0), 0u) << message;
  EXPECT_NE(message.find("does not fit in GPU memory (the largest heap is"), std::string::npos) << message;
}

TEST_F(ResourceLimits, ImageWiderThanTheDeviceAllowsNamesItself) {
  const uint32_t side = ctx().properties().limits.maxImageDimension2D;
  const std::string message = errorOf([&] {
    vk::Image image(ctx(), side + 1, 4, VK_FORMAT_R32G32B32A32_SFLOAT, VK_IMAGE_USAGE_STORAGE_BIT, "wide test image");
  });
  EXPECT_EQ(message, "wide test image: " + std::to_string(side + 1) + " x 4 pixels does not fit the device's images "
                     "(1 to " + std::to_string(side) + " pixels a side)");
}

TEST_F(ResourceLimits, TimingHistoryKeepsTheLatestFramesUpToItsBound) {
  render::GpuTimer timer(ctx(), /* maxScopes = */ 4, /* maxHistoryFrames = */ 8);
  for (int frame = 0; frame < 20; ++frame) {
    ctx().submitAndWait([&](VkCommandBuffer cmd) {
      timer.beginFrame(cmd);
      timer.begin(cmd, "every frame");
      timer.end(cmd);
      if (frame < 5) {
        timer.begin(cmd, "first five");
        timer.end(cmd);
      }
    });
    timer.collect();
  }
  ASSERT_EQ(timer.history().size(), 2u);
  EXPECT_EQ(timer.history()[0].name, "every frame");
  EXPECT_EQ(timer.history()[0].milliseconds.size(), 8u);
  EXPECT_EQ(timer.history()[1].milliseconds.size(), 5u);
  for (double ms : timer.history()[0].milliseconds) EXPECT_GE(ms, 0.0);
  timer.clearHistory();
  EXPECT_TRUE(timer.history().empty());
  ctx().submitAndWait([&](VkCommandBuffer cmd) {
    timer.beginFrame(cmd);
    timer.begin(cmd, "after clearing");
    timer.end(cmd);
  });
  timer.collect();
  ASSERT_EQ(timer.history().size(), 1u);
  EXPECT_EQ(timer.history()[0].milliseconds.size(), 1u);
}

}  // namespace
}  // namespace restir::test
