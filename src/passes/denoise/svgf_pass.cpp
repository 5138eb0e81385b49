// SVGF: history images, descriptor sets per level and parity, and the per-frame dispatches.
#include "passes/denoise/svgf_pass.h"

#include <algorithm>
#include <cmath>

#include "frame/renderer_settings.h"
#include "passes/denoise/bilateral_pass.h"

namespace restir::passes {
namespace {

const uint32_t kReproject[] =
#include "svgf_reproject_comp.inc"
    ;
const uint32_t kVariance[] =
#include "svgf_variance_comp.inc"
    ;
const uint32_t kAtrous[] =
#include "svgf_atrous_comp.inc"
    ;

}  // namespace

SvgfPass::SvgfPass(const render::PassResources& resources) : m_resources(resources) {}

bool SvgfPass::enabled(const render::RendererSettings& settings) const {
  return settings.direct.mode != DirectMode::Preview && settings.denoise.mode == DenoiseMode::Svgf;
}

void SvgfPass::allocate(VkCommandBuffer cmd) {
  const vk::Context& ctx = m_resources.ctx;
  const vk::MemoryScope memory(ctx, vk::MemoryCategory::Denoiser);
  const render::GBuffer& gbuffer = m_resources.gbuffer;
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  auto image = [&](VkFormat format, const char* name) {
    return vk::Image(ctx, gbuffer.width(), gbuffer.height(), format, usage, name);
  };
  // Formats: denoise_io.h. 32 bytes a pixel: colour history 2 x 8, moments 2 x 4, ping 8. The
  // frame's lighting image (rgba16f, dead once reprojection read it) serves as the second
  // a-trous image: reprojection writes the integrated colour into it, level 0 its output, and
  // the last level's output is it or ping.
  const VkFormat half = VK_FORMAT_R16G16B16A16_SFLOAT;
  m_color = {image(half, "svgf colour history 0"), image(half, "svgf colour history 1")};
  m_moments = {image(VK_FORMAT_R16G16_SFLOAT, "svgf moments 0"), image(VK_FORMAT_R16G16_SFLOAT, "svgf moments 1")};
  const bool variance = m_resources.aovs.variance;  // else a 1 x 1 placeholder (render::AovImages)
  m_variance = vk::Image(ctx, variance ? gbuffer.width() : 1, variance ? gbuffer.height() : 1,
                         VK_FORMAT_R32G32B32A32_SFLOAT, usage, "svgf variance");
  m_ping = image(half, "svgf ping");
  for (const vk::Image* i : {&m_color[0], &m_color[1], &m_moments[0], &m_moments[1], &m_variance, &m_ping}) {
    vk::transitionImage(cmd, i->handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
  }

  const VkShaderStageFlags stages = VK_SHADER_STAGE_COMPUTE_BIT;
  std::vector<vk::DescriptorSet::Binding> bindings;
  for (uint32_t b = shared::kSvgfBindingLighting; b <= shared::kSvgfBindingColor; ++b) {
    bindings.push_back({b, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages});
  }
  for (uint32_t parity = 0; parity < 2; ++parity) {
    auto& sets = m_sets[parity];
    for (auto& set : sets) set = vk::DescriptorSet(ctx, bindings, 0, "svgf");
    // Reprojection writes the integrated colour over the lighting, variance reads it and writes ping.
    writeSet(sets[0], parity, lighting(), m_ping);
    // Level i reads level i - 1's output (level 0: ping) and writes the other image: the lighting
    // image for even levels, ping for odd ones; level 0 also writes the colour history.
    const vk::Image* in = &m_ping;
    for (uint32_t i = 0; i < shared::kSvgfMaxIterations; ++i) {
      const vk::Image* out = levelOutput(i);
      writeSet(sets[1 + i], parity, *in, *out);
      in = out;
    }
  }
  const std::vector<VkDescriptorSetLayout> layouts = m_resources.setLayouts(m_sets[0][0].layout());
  const uint32_t push = uint32_t(sizeof(shared::SvgfConstants));
  m_reproject = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kReproject), layouts, push, "svgf reproject");
  m_varianceEstimate = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kVariance), layouts, push, "svgf variance");
  m_atrous = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kAtrous), layouts, push, "svgf a-trous");
}

SvgfPass::~SvgfPass() = default;

void SvgfPass::writeSet(vk::DescriptorSet& set, uint32_t parity, const vk::Image& atrousIn,
                        const vk::Image& atrousOut) {
  set.writeStorageImage(shared::kSvgfBindingLighting, m_resources.images.lighting().view());
  set.writeStorageImage(shared::kSvgfBindingPrevColor, m_color[1 - parity].view());
  set.writeStorageImage(shared::kSvgfBindingPrevMoments, m_moments[1 - parity].view());
  set.writeStorageImage(shared::kSvgfBindingMoments, m_moments[parity].view());
  set.writeStorageImage(shared::kSvgfBindingIntegrated, lighting().view());
  set.writeStorageImage(shared::kSvgfBindingVariance, m_variance.view());
  set.writeStorageImage(shared::kSvgfBindingAtrousIn, atrousIn.view());
  set.writeStorageImage(shared::kSvgfBindingAtrousOut, atrousOut.view());
  set.writeStorageImage(shared::kSvgfBindingColor, m_color[parity].view());
}

void SvgfPass::record(render::FrameContext& frame) {
  const VkCommandBuffer cmd = frame.cmd;
  if (!m_reproject) allocate(cmd);  // made on first use: most frames never run SVGF
  if (frame.historyCut) m_historyValid = false;
  const auto scope = frame.timer.scope(cmd, "svgf");
  const SvgfSettings& s = frame.settings.denoise.svgf;
  shared::SvgfConstants c{};
  c.temporalAlpha = s.temporalAlpha;
  c.momentsAlpha = s.momentsAlpha;
  c.maxHistory = std::max(1.0f, s.maxHistory);
  c.historyValid = m_historyValid && m_resources.gbuffer.hasPrevious() ? 1u : 0u;
  c.depthTolerance = s.depthTolerance;
  c.normalTolerance = std::cos(glm::radians(s.normalToleranceDegrees));
  c.sigmaDepth = s.sigmaDepth;
  c.normalPower = s.normalPower;
  c.sigmaLuminance = s.sigmaLuminance;
  c.spatialHistory = 4;
  const uint32_t g = shared::kDenoiseGroupSize;
  const uint32_t gx = (m_resources.width() + g - 1) / g, gy = (m_resources.height() + g - 1) / g;
  const auto& sets = m_sets[m_parity];
  auto dispatch = [&](const vk::ComputePipeline& pipeline, const vk::DescriptorSet& set) {
    pipeline.dispatch(cmd, m_resources.sets(set.set()), &c, sizeof(c), gx, gy);
    denoiseBarrier(cmd);
  };
  dispatch(*m_reproject, sets[0]);
  dispatch(*m_varianceEstimate, sets[0]);
  const uint32_t levels = std::clamp(s.iterations, 1u, shared::kSvgfMaxIterations);
  for (uint32_t i = 0; i < levels; ++i) {
    c.stepSize = 1 << i;
    c.lastIteration = i + 1 == levels ? 1u : 0u;
    dispatch(*m_atrous, sets[1 + i]);
  }
  m_historyValid = true;
  m_parity ^= 1u;
  m_output = levelOutput(levels - 1);
  frame.composited = m_output;
}

}  // namespace restir::passes
