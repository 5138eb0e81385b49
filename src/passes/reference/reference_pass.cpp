// Reference pass: pipeline, running-sum image, one dispatch per batch of samples.
#include "passes/reference/reference_pass.h"

#include "frame/renderer_settings.h"
#include "passes/indirect/path_tracing_pipeline.h"
#include "shared/brdf.h"

namespace restir::passes {
namespace {

const uint32_t kReference[] =
#include "reference_rgen.inc"
    ;

}  // namespace

ReferencePass::ReferencePass(const render::PassResources& resources) : m_resources(resources) {}

ReferencePass::~ReferencePass() = default;

void ReferencePass::record(render::FrameContext& frame) {
  if (!m_pipeline) {  // made on first use: real-time renderers never need it
    const vk::Context& ctx = m_resources.ctx;
    const vk::MemoryScope memory(ctx, vk::MemoryCategory::FrameImages);
    m_sum = vk::Image(ctx, m_resources.width(), m_resources.height(), VK_FORMAT_R32G32B32A32_SFLOAT,
                      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "reference sum");
    vk::transitionImage(frame.cmd, m_sum.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    m_set = vk::DescriptorSet(ctx, {{shared::kReferenceBindingSum, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1,
                                     VK_SHADER_STAGE_RAYGEN_BIT_KHR}},
                              0, "reference");
    m_set.writeStorageImage(shared::kReferenceBindingSum, m_sum.view());
    m_pipeline = makePathTracingPipeline(m_resources, vk::spirv(kReference), m_set.layout(), "reference");
  }
  const auto scope = frame.timer.scope(frame.cmd, "reference");
  const IndirectSettings& settings = frame.settings.indirect;
  shared::PathTracingConstants c = pathTracingConstants(
      m_resources.scene.lights(), frame.settings.direct.lambertOnly ? shared::kLobeDiffuse : shared::kLobesAll);
  c.candidates = 1;  // one light chosen by power: its pdf is exact, so MIS uses the true density
  c.maxBounces = std::max(1u, settings.bounces);
  c.rrStart = std::max(2u, settings.rrStart);
  c.clampMax = 0.0f;
  c.frameIndex = m_samples;
  c.seed = frame.settings.seed;
  c.samples = frame.referenceSamples;
  c.totalSamples = m_samples + frame.referenceSamples;
  m_pipeline->trace(frame.cmd, m_resources.sets(m_set.set()), &c, sizeof(c), m_resources.width(),
                    m_resources.height());
  m_samples += frame.referenceSamples;
}

}  // namespace restir::passes
