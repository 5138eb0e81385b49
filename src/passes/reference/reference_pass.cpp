// Reference pass: pipeline, running-sum image, one dispatch per batch of samples.
#include "passes/reference/reference_pass.h"

namespace restir::passes {
namespace {

const uint32_t kReference[] =
#include "reference_rgen.inc"
    ;

}  // namespace

ReferencePass::ReferencePass(const vk::Context& ctx, const render::GpuScene& scene, const GBufferPass& gbuffer,
                             const DirectLightingPass& direct)
    : m_gbuffer(gbuffer), m_resources(ctx, scene, direct) {
  m_sum = vk::Image(ctx, gbuffer.width(), gbuffer.height(), VK_FORMAT_R32G32B32A32_SFLOAT,
                    VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "reference sum");
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vk::transitionImage(cmd, m_sum.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
  });
  m_set = m_resources.makeSet("reference");
  m_set.writeStorageImage(shared::kPathBindingImage0, m_sum.view());
  m_set.writeStorageImage(shared::kPathBindingImage1, m_sum.view());  // unused by the shader; bound for validity
  m_set.writeStorageImage(shared::kPathBindingImage2, m_sum.view());  // likewise
  m_pipeline = m_resources.makePipeline(vk::spirv(kReference), gbuffer.setLayout(), m_set.layout(), "reference");
  m_sceneSet = scene.set();
}

ReferencePass::~ReferencePass() = default;

void ReferencePass::record(VkCommandBuffer cmd, uint32_t samples, const IndirectSettings& settings, uint32_t lobes,
                           uint32_t seed) {
  shared::PathTracingConstants c = m_resources.baseConstants(lobes);
  c.candidates = 1;  // one light chosen by power: its pdf is exact, so MIS uses the true density
  c.maxBounces = std::max(1u, settings.bounces);
  c.rrStart = std::max(2u, settings.rrStart);
  c.clampMax = 0.0f;
  c.frameIndex = m_samples;
  c.seed = seed;
  c.samples = samples;
  c.totalSamples = m_samples + samples;
  m_pipeline->trace(cmd, {m_sceneSet, m_gbuffer.currentSet(), m_set.set()}, &c, sizeof(c), m_gbuffer.width(),
                    m_gbuffer.height());
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_ACCESS_SHADER_WRITE_BIT,
                    VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
  m_samples += samples;
}

}  // namespace restir::passes
