// G-buffer pass: pipeline and the per-frame trace.
#include "passes/gbuffer/gbuffer_pass.h"

namespace restir::passes {
namespace {

const uint32_t kRaygen[] =
#include "gbuffer_rgen.inc"
    ;
const uint32_t kClosestHit[] =
#include "gbuffer_rchit.inc"
    ;
const uint32_t kMiss[] =
#include "gbuffer_rmiss.inc"
    ;
const uint32_t kAlphaMask[] =
#include "alpha_mask_rahit.inc"
    ;

}  // namespace

GBufferPass::GBufferPass(const render::PassResources& resources) : m_resources(resources) {
  vk::RayTracingPipelineDesc desc;
  desc.name = "gbuffer";
  desc.raygen = vk::spirv(kRaygen);
  desc.misses = {vk::spirv(kMiss)};
  desc.hitGroups = {{vk::spirv(kClosestHit), vk::spirv(kAlphaMask)}};
  desc.setLayouts = resources.setLayouts();
  desc.maxRecursionDepth = 1;
  m_pipeline = std::make_unique<vk::RayTracingPipeline>(resources.ctx, desc);
}

GBufferPass::~GBufferPass() = default;

void GBufferPass::record(render::FrameContext& frame) {
  const auto scope = frame.timer.scope(frame.cmd, "gbuffer");
  m_pipeline->trace(frame.cmd, m_resources.sets(), nullptr, 0, m_resources.width(), m_resources.height());
}

}  // namespace restir::passes
