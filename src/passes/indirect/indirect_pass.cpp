// Indirect pass: pipeline and the per-frame trace.
#include "passes/indirect/indirect_pass.h"

#include "frame/renderer_settings.h"
#include "passes/indirect/path_tracing_pipeline.h"
#include "shared/brdf.h"

namespace restir::passes {
namespace {

const uint32_t kIndirect[] =
#include "indirect_rgen.inc"
    ;
const uint32_t kIndirectAovs[] =
#include "indirect_aovs_rgen.inc"
    ;

}  // namespace

IndirectPass::IndirectPass(const render::PassResources& resources) : m_resources(resources) {
  const VkShaderStageFlags stages = VK_SHADER_STAGE_RAYGEN_BIT_KHR;
  m_set = vk::DescriptorSet(resources.ctx,
                            {
                                {shared::kIndirectBindingLighting, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kIndirectBindingIndirect, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kIndirectBindingDirect, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                            },
                            0, "indirect");
  m_set.writeStorageImage(shared::kIndirectBindingLighting, resources.images.lighting().view());
  m_set.writeStorageImage(shared::kIndirectBindingIndirect, resources.images.indirect().view());
  m_set.writeStorageImage(shared::kIndirectBindingDirect, resources.images.direct().view());
  // The shader with the AOV writes only for a renderer that keeps those AOVs (indirect.glsl).
  const bool aovs = resources.aovs.direct || resources.aovs.indirect;
  m_pipeline = makePathTracingPipeline(resources, aovs ? vk::spirv(kIndirectAovs) : vk::spirv(kIndirect), m_set.layout(),
                                       "indirect");
}

IndirectPass::~IndirectPass() = default;

bool IndirectPass::enabled(const render::RendererSettings& settings) const {
  return settings.direct.mode != DirectMode::Preview && settings.indirect.mode != IndirectMode::RestirGi;
}

void IndirectPass::record(render::FrameContext& frame) {
  const IndirectSettings& settings = frame.settings.indirect;
  if (!settings.pathActive()) {
    if (!m_cleared) {
      const VkClearColorValue black{{0.0f, 0.0f, 0.0f, 1.0f}};
      const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(frame.cmd, m_resources.images.indirect().handle(), VK_IMAGE_LAYOUT_GENERAL, &black, 1,
                           &range);
      m_cleared = true;
    }
    return;
  }
  m_cleared = false;
  const auto scope = frame.timer.scope(frame.cmd, "indirect");
  const shared::PathTracingConstants c = indirectPathConstants(m_resources, frame);
  m_pipeline->trace(frame.cmd, m_resources.sets(m_set.set()), &c, sizeof(c), m_resources.width(),
                    m_resources.height());
}

}  // namespace restir::passes
