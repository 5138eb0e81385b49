// Composite pass: pipeline, lighting/accumulation images.
#include "passes/composite/composite_pass.h"

namespace restir::passes {
namespace {

const uint32_t kComposite[] =
#include "composite_comp.inc"
    ;

}  // namespace

CompositePass::CompositePass(const vk::Context& ctx, const GBufferPass& gbuffer) : m_ctx(ctx), m_gbuffer(gbuffer) {
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  m_lighting = vk::Image(ctx, gbuffer.width(), gbuffer.height(), VK_FORMAT_R32G32B32A32_SFLOAT, usage, "lighting");
  for (uint32_t i = 0; i < 2; ++i) {
    m_accum[i] = vk::Image(ctx, gbuffer.width(), gbuffer.height(), VK_FORMAT_R32G32B32A32_SFLOAT, usage,
                           i == 0 ? "accumulation 0" : "accumulation 1");
  }
  const VkShaderStageFlags stages = VK_SHADER_STAGE_COMPUTE_BIT;
  for (uint32_t parity = 0; parity < 2; ++parity) {
    m_sets[parity] = vk::DescriptorSet(ctx,
                                       {{shared::kCompositeBindingLighting, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                        {shared::kCompositeBindingAccum, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                        {shared::kCompositeBindingHistory, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages}},
                                       0, "composite");
    m_sets[parity].writeStorageImage(shared::kCompositeBindingAccum, m_accum[parity].view());
    m_sets[parity].writeStorageImage(shared::kCompositeBindingHistory, m_accum[1 - parity].view());
  }
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    for (const vk::Image* i : {&m_lighting, &m_accum[0], &m_accum[1]}) {
      vk::transitionImage(cmd, i->handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    }
  });
  const std::vector<VkDescriptorSetLayout> layouts = {gbuffer.setLayout(), m_sets[0].layout(), gbuffer.setLayout()};
  m_pipeline = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kComposite), layouts,
                                                     uint32_t(sizeof(shared::CompositeConstants)), "composite");
}

VkDescriptorSet CompositePass::setFor(const vk::Image& lighting) {
  if (lighting.view() != m_boundLighting[m_parity]) {
    m_sets[m_parity].writeStorageImage(shared::kCompositeBindingLighting, lighting.view());
    m_boundLighting[m_parity] = lighting.view();
  }
  return m_sets[m_parity].set();
}

void CompositePass::record(VkCommandBuffer cmd, const vk::Image& lighting, const shared::CompositeConstants& c) {
  const uint32_t g = shared::kCompositeGroupSize;
  m_pipeline->dispatch(cmd, {m_gbuffer.currentSet(), setFor(lighting), m_gbuffer.previousSet()}, &c, sizeof(c),
                       (m_gbuffer.width() + g - 1) / g, (m_gbuffer.height() + g - 1) / g);
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                    VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
  if (c.accumulateMode != shared::kAccumulateOff) m_parity ^= 1u;
}

}  // namespace restir::passes
