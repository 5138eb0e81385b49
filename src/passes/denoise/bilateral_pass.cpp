// Joint bilateral denoiser: output image, pipeline, dispatch.
#include "passes/denoise/bilateral_pass.h"

#include <algorithm>

#include "frame/renderer_settings.h"

namespace restir::passes {
namespace {

const uint32_t kBilateral[] =
#include "bilateral_comp.inc"
    ;

}  // namespace

void denoiseBarrier(VkCommandBuffer cmd) {
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT);
}

BilateralPass::BilateralPass(const render::PassResources& resources) : m_resources(resources) {}

BilateralPass::~BilateralPass() = default;

bool BilateralPass::enabled(const render::RendererSettings& settings) const {
  return settings.direct.mode != DirectMode::Preview && settings.denoise.mode == DenoiseMode::Bilateral;
}

void BilateralPass::record(render::FrameContext& frame) {
  if (!m_pipeline) {  // made on first use: most frames never denoise this way
    const vk::Context& ctx = m_resources.ctx;
    const vk::MemoryScope memory(ctx, vk::MemoryCategory::Denoiser);
    const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    m_output = vk::Image(ctx, m_resources.width(), m_resources.height(), VK_FORMAT_R16G16B16A16_SFLOAT, usage,
                         "bilateral");
    vk::transitionImage(frame.cmd, m_output.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    const VkShaderStageFlags stages = VK_SHADER_STAGE_COMPUTE_BIT;
    m_set = vk::DescriptorSet(ctx,
                              {{shared::kBilateralBindingInput, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                               {shared::kBilateralBindingOutput, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages}},
                              0, "bilateral");
    m_set.writeStorageImage(shared::kBilateralBindingInput, m_resources.images.lighting().view());
    m_set.writeStorageImage(shared::kBilateralBindingOutput, m_output.view());
    m_pipeline = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kBilateral), m_resources.setLayouts(m_set.layout()),
                                                       uint32_t(sizeof(shared::BilateralConstants)), "bilateral");
  }
  const auto scope = frame.timer.scope(frame.cmd, "denoise");
  const BilateralSettings& s = frame.settings.denoise.bilateral;
  shared::BilateralConstants c{};
  c.radius = int(std::min(s.radius, shared::kBilateralMaxRadius));
  c.sigmaSpatial = s.sigmaSpatial;
  c.sigmaPosition = s.sigmaPosition;
  c.normalPower = s.normalPower;
  c.demodulate = s.demodulate ? 1u : 0u;
  const uint32_t g = shared::kDenoiseGroupSize;
  m_pipeline->dispatch(frame.cmd, m_resources.sets(m_set.set()), &c, sizeof(c), (m_resources.width() + g - 1) / g,
                       (m_resources.height() + g - 1) / g);
  frame.composited = &m_output;
}

}  // namespace restir::passes
