// Composite pass: pipeline, accumulation images and the accumulation decisions.
#include "passes/composite/composite_pass.h"

#include <algorithm>
#include <cmath>

#include "frame/renderer_settings.h"

namespace restir::passes {
namespace {

const uint32_t kComposite[] =
#include "composite_comp.inc"
    ;

}  // namespace

CompositePass::CompositePass(const render::PassResources& resources) : m_resources(resources) {
  const vk::Context& ctx = resources.ctx;
  const VkShaderStageFlags stages = VK_SHADER_STAGE_COMPUTE_BIT;
  for (uint32_t parity = 0; parity < 2; ++parity) {
    m_sets[parity] = vk::DescriptorSet(ctx,
                                       {{shared::kCompositeBindingLighting, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                        {shared::kCompositeBindingAccum, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                        {shared::kCompositeBindingHistory, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages}},
                                       0, "composite");
  }
  allocateAccumulation(1, 1);
  m_pipeline = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kComposite), resources.setLayouts(m_sets[0].layout()),
                                                     uint32_t(sizeof(shared::CompositeConstants)), "composite");
}

CompositePass::~CompositePass() = default;

void CompositePass::allocateAccumulation(uint32_t width, uint32_t height) {
  const vk::Context& ctx = m_resources.ctx;
  const vk::MemoryScope memory(ctx, vk::MemoryCategory::FrameImages);
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  for (uint32_t i = 0; i < 2; ++i) {
    m_accum[i] = vk::Image(ctx, width, height, VK_FORMAT_R32G32B32A32_SFLOAT, usage,
                           i == 0 ? "accumulation 0" : "accumulation 1");
  }
  for (uint32_t parity = 0; parity < 2; ++parity) {
    m_sets[parity].writeStorageImage(shared::kCompositeBindingAccum, m_accum[parity].view());
    m_sets[parity].writeStorageImage(shared::kCompositeBindingHistory, m_accum[1 - parity].view());
  }
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    for (const vk::Image* i : {&m_accum[0], &m_accum[1]}) {
      vk::transitionImage(cmd, i->handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    }
  });
}

bool CompositePass::enabled(const render::RendererSettings& settings) const {
  return settings.direct.mode != DirectMode::Preview;
}

VkDescriptorSet CompositePass::setFor(const vk::Image& lighting) {
  if (lighting.view() != m_boundLighting[m_parity]) {
    m_sets[m_parity].writeStorageImage(shared::kCompositeBindingLighting, lighting.view());
    m_boundLighting[m_parity] = lighting.view();
  }
  return m_sets[m_parity].set();
}

void CompositePass::skipped() {
  m_accumulated = 0;
  m_history = false;
}

void CompositePass::resetHistory() {
  m_accumulated = 0;
  m_history = false;
}

void CompositePass::record(render::FrameContext& frame) {
  const render::RendererSettings& s = frame.settings;
  // Accumulate while nothing moves (same camera, no animated instances): a running mean; while
  // something moves: reprojected exponential accumulation. Camera cuts drop the history.
  if (!s.accumulate || !frame.still) m_accumulated = 0;
  shared::CompositeConstants c{};
  if (s.accumulate && frame.still) {
    c.accumulateMode = shared::kAccumulateMean;
    c.accumulatedFrames = m_accumulated;
  } else if (s.accumulate && s.historyWeight > 0.0f) {
    const float w = std::clamp(s.historyWeight, 0.0f, 0.99f);
    c.accumulateMode = shared::kAccumulateReprojected;
    c.historyValid = m_history && m_resources.gbuffer.hasPrevious() && !frame.historyCut ? 1u : 0u;
    c.maxHistory = 1.0f / (1.0f - w);
    c.depthTolerance = s.denoise.svgf.depthTolerance;
    c.normalCosTolerance = std::cos(glm::radians(s.denoise.svgf.normalToleranceDegrees));
  }
  if (c.accumulateMode != shared::kAccumulateOff &&
      (m_accum[0].width() != m_resources.width() || m_accum[0].height() != m_resources.height())) {
    allocateAccumulation(m_resources.width(), m_resources.height());  // before the sets are bound
    c.historyValid = 0u;
  }
  {
    const auto scope = frame.timer.scope(frame.cmd, "composite");
    const vk::Image& lighting = frame.composited ? *frame.composited : m_resources.images.lighting();
    const uint32_t g = shared::kCompositeGroupSize;
    m_pipeline->dispatch(frame.cmd, m_resources.sets(setFor(lighting)), &c, sizeof(c),
                         (m_resources.width() + g - 1) / g, (m_resources.height() + g - 1) / g);
  }
  if (c.accumulateMode != shared::kAccumulateOff) m_parity ^= 1u;
  if (c.accumulateMode == shared::kAccumulateMean) ++m_accumulated;
  m_history = c.accumulateMode != shared::kAccumulateOff;
}

}  // namespace restir::passes
