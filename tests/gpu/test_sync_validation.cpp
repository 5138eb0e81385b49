// Khronos synchronization validation (issue 14): a context with ContextOptions::syncValidation
// reports a planted write-after-write hazard as SYNC-HAZARD, and every pipeline configuration
// (each direct mode and reuse, light tiles, unbiased visibility reuse, spatial feedback,
// indirect paths, both denoisers, accumulation, reference mode, AOV readback) renders a moving
// camera over a moving object with no hazard and no other validation error.
#include <cstdio>
#include <string>
#include <vector>

#include "gpu_test_util.h"
#include "scene/camera_path.h"
#include "scene/loader.h"
#include "vk/resources.h"

namespace restir::test {
namespace {

vk::ContextOptions syncOptions() {
  vk::ContextOptions options;
  options.validation = true;
  options.syncValidation = true;
  return options;
}

TEST(SyncValidation, PlantedWriteAfterWriteIsReportedAsAHazard) {
  vk::ContextOptions options = syncOptions();
  options.printValidationMessages = false;
  vk::Context ctx(options);
  ASSERT_TRUE(ctx.syncValidationEnabled());
  vk::Buffer source(ctx, 256, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload, "source");
  vk::Buffer target(ctx, 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::DeviceLocal, "target");
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    const VkBufferCopy region{0, 0, 256};
    vkCmdCopyBuffer(cmd, source.handle(), target.handle(), 1, &region);
    vkCmdCopyBuffer(cmd, source.handle(), target.handle(), 1, &region);  // no barrier between the writes
  });
  EXPECT_GE(ctx.syncHazardCount(), 1u);
}

struct Configuration {
  const char* name;
  render::RendererSettings settings;
};

std::vector<Configuration> configurations() {
  std::vector<Configuration> list;
  auto add = [&](const char* name, auto change) {
    render::RendererSettings s;
    s.width = 24;
    s.height = 16;
    s.jitter = true;
    change(s);
    list.push_back({name, s});
  };
  add("preview", [](render::RendererSettings& s) { s.direct.mode = passes::DirectMode::Preview; });
  add("uniform", [](render::RendererSettings& s) { s.direct.mode = passes::DirectMode::Uniform; });
  add("ris", [](render::RendererSettings& s) { s.direct.mode = passes::DirectMode::Ris; });
  add("restir temporal", [](render::RendererSettings& s) { s.direct.reuse = passes::ReuseMode::Temporal; });
  add("restir spatial x2", [](render::RendererSettings& s) {
    s.direct.reuse = passes::ReuseMode::Spatial;
    s.direct.spatialIterations = 2;
  });
  add("restir unbiased, feedback, light tiles", [](render::RendererSettings& s) {
    s.direct.bias = passes::BiasMode::Unbiased;
    s.direct.spatialFeedback = true;
    s.direct.lightTiles = passes::LightTiles::On;
  });
  add("indirect off", [](render::RendererSettings& s) { s.indirect.mode = passes::IndirectMode::Off; });
  add("restir gi unbiased", [](render::RendererSettings& s) {
    s.indirect.mode = passes::IndirectMode::RestirGi;
    s.restirGi.bias = passes::BiasMode::Unbiased;
  });
  add("restir gi biased + svgf", [](render::RendererSettings& s) {
    s.indirect.mode = passes::IndirectMode::RestirGi;
    s.restirGi.bias = passes::BiasMode::Biased;
    s.denoise.mode = passes::DenoiseMode::Svgf;
  });
  add("bilateral", [](render::RendererSettings& s) { s.denoise.mode = passes::DenoiseMode::Bilateral; });
  add("svgf + accumulate", [](render::RendererSettings& s) {
    s.denoise.mode = passes::DenoiseMode::Svgf;
    s.accumulate = true;
  });
  add("reference", [](render::RendererSettings& s) { s.mode = render::RenderMode::Reference; });
  return list;
}

TEST(SyncValidation, EveryPipelineConfigurationIsFreeOfHazards) {
  vk::Context ctx(syncOptions());
  const scene::Scene s = scene::loadScene("builtin:default");
  const scene::Camera base = s.cameras.empty() ? scene::framingCamera(s.bounds()) : s.cameras.front();
  const scene::CameraPath path = scene::CameraPath::orbit(base, s.bounds(), /* framesPerTurn = */ 24.0f);
  for (const Configuration& c : configurations()) {
    const uint32_t errorsBefore = ctx.validationErrorCount();
    render::Renderer renderer(ctx, s, c.settings);
    for (uint32_t f = 0; f < 4; ++f) {
      render::FrameInput in;
      in.frame = float(f);
      in.frameIndex = f;
      in.camera = path.at(base, float(f));
      in.prevCamera = f > 0 ? path.at(base, float(f) - 1.0f) : in.camera;
      if (c.settings.mode == render::RenderMode::Reference) {
        renderer.renderReference(in, 2);
      } else {
        renderer.render(in);
      }
    }
    for (render::Aov aov : {render::Aov::Color, render::Aov::Direct, render::Aov::Denoised}) renderer.readback(aov);
    EXPECT_EQ(ctx.syncHazardCount(), 0u) << c.name;
    EXPECT_EQ(ctx.validationErrorCount(), errorsBefore) << c.name;
    std::printf("sync validation: %-40s %u hazard(s), %u error(s) so far\n", c.name, ctx.syncHazardCount(),
                ctx.validationErrorCount());
  }
}

}  // namespace
}  // namespace restir::test
