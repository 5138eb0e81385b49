// Bare-trace pass: pipeline, output image, one dispatch.
#include "passes/trace_only/trace_only_pass.h"

#include "frame/renderer_settings.h"

namespace restir::passes {
namespace {

const uint32_t kTraceOnly[] =
#include "trace_only_rgen.inc"
    ;
const uint32_t kShadowMiss[] =
#include "shadow_rmiss.inc"
    ;
const uint32_t kAlphaMask[] =
#include "alpha_mask_rahit.inc"
    ;

}  // namespace

TraceOnlyPass::TraceOnlyPass(const render::PassResources& resources) : m_resources(resources) {}

TraceOnlyPass::~TraceOnlyPass() = default;

bool TraceOnlyPass::enabled(const render::RendererSettings& settings) const {
  return settings.traceOnly != TraceOnly::Off;
}

void TraceOnlyPass::record(render::FrameContext& frame) {
  if (!m_pipeline) {
    const vk::Context& ctx = m_resources.ctx;
    m_output = vk::Image(ctx, m_resources.width(), m_resources.height(), VK_FORMAT_R32G32B32A32_SFLOAT,
                         VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "trace-only");
    vk::transitionImage(frame.cmd, m_output.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    m_set = vk::DescriptorSet(ctx, {{shared::kTraceOnlyBindingOutput, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1,
                                     VK_SHADER_STAGE_RAYGEN_BIT_KHR}},
                              0, "trace-only");
    m_set.writeStorageImage(shared::kTraceOnlyBindingOutput, m_output.view());
    vk::RayTracingPipelineDesc desc;
    desc.name = "trace-only";
    desc.raygen = vk::spirv(kTraceOnly);
    desc.misses = {vk::spirv(kShadowMiss)};
    desc.hitGroups = {{vk::SpirvCode{}, vk::spirv(kAlphaMask)}};  // alpha-masked geometry as the passes see it
    desc.setLayouts = m_resources.setLayouts(m_set.layout());
    desc.pushConstantBytes = sizeof(shared::TraceOnlyConstants);
    m_pipeline = std::make_unique<vk::RayTracingPipeline>(ctx, desc);
  }
  const TraceOnly mode = frame.settings.traceOnly;
  const char* scope = mode == TraceOnly::Primary ? "trace-primary" : mode == TraceOnly::Shadow ? "trace-shadow"
                                                                                              : "trace-random";
  const auto timed = frame.timer.scope(frame.cmd, scope);
  shared::TraceOnlyConstants c{};
  c.mode = mode == TraceOnly::Primary ? shared::kTracePrimary
           : mode == TraceOnly::Shadow ? shared::kTraceShadow
                                       : shared::kTraceRandom;
  c.lightCount = m_resources.scene.lights().count();
  c.frameIndex = frame.frameIndex;
  m_pipeline->trace(frame.cmd, m_resources.sets(m_set.set()), &c, sizeof(c), m_resources.width(),
                    m_resources.height());
}

}  // namespace restir::passes
