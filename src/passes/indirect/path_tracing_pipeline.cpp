// Shared path-tracing pipeline (path_tracing_pipeline.h).
#include "passes/indirect/path_tracing_pipeline.h"

#include <algorithm>

#include "frame/renderer_settings.h"
#include "shared/lights.h"
#include "passes/restir/restir_io.h"

namespace restir::passes {
namespace {

const uint32_t kBounceMiss[] =
#include "gbuffer_rmiss.inc"
    ;
const uint32_t kShadowMiss[] =
#include "shadow_rmiss.inc"
    ;
const uint32_t kClosestHit[] =
#include "gbuffer_rchit.inc"
    ;
const uint32_t kAlphaMask[] =
#include "alpha_mask_rahit.inc"
    ;

}  // namespace

std::unique_ptr<vk::RayTracingPipeline> makePathTracingPipeline(const render::PassResources& resources,
                                                                vk::SpirvCode raygen, VkDescriptorSetLayout passLayout,
                                                                const char* name) {
  vk::RayTracingPipelineDesc desc;
  desc.name = name;
  desc.raygen = raygen;
  desc.misses = {vk::spirv(kBounceMiss), vk::spirv(kShadowMiss)};  // kPathMissBounce, kPathMissShadow
  desc.hitGroups = {{vk::spirv(kClosestHit), vk::spirv(kAlphaMask)}};
  desc.setLayouts = resources.setLayouts(passLayout);
  desc.pushConstantBytes = sizeof(shared::PathTracingConstants);
  desc.maxRecursionDepth = 1;  // the bounce loop is iterative in the raygen shader
  return std::make_unique<vk::RayTracingPipeline>(resources.ctx, desc);
}

shared::PathTracingConstants pathTracingConstants(const render::GpuLights& lights, uint32_t lobes) {
  shared::PathTracingConstants c{};
  c.lightCount = lights.count();
  c.source = lights.hasPowerTable() ? shared::kSourcePower : shared::kSourceUniform;
  c.candidates = 1;
  c.lobes = lobes;
  c.environmentLight = lights.list().environmentIndex;
  c.directMisSource = shared::kInvalidLight;
  return c;
}

shared::PathTracingConstants indirectPathConstants(const render::PassResources& resources,
                                                   const render::FrameContext& frame) {
  const IndirectSettings& settings = frame.settings.indirect;
  shared::PathTracingConstants c = pathTracingConstants(
      resources.scene.lights(), frame.settings.direct.lambertOnly ? shared::kLobeDiffuse : shared::kLobesAll);
  c.candidates = std::max(1u, settings.candidates);
  c.maxBounces = settings.bounces;
  c.rrStart = std::max(2u, settings.rrStart);
  c.clampMax = settings.clamp;
  c.frameIndex = frame.frameIndex;
  c.seed = frame.settings.seed;
  c.directMisSource = frame.directMis.enabled ? frame.directMis.source : shared::kInvalidLight;
  c.directMisBoost = frame.directMis.lightBoost;
  return c;
}

}  // namespace restir::passes
