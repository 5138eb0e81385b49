// ReSTIR GI: resources made on first use, pipelines, and the per-frame stage sequence.
#include "passes/restir_gi/restir_gi_pass.h"

#include <algorithm>
#include <cmath>

#include "frame/renderer_settings.h"
#include "passes/indirect/path_tracing_pipeline.h"
#include "passes/restir/restir_io.h"
#include "shared/brdf.h"
#include "shared/resampling.h"
#include "shared/rng.h"

namespace restir::passes {
namespace {

const uint32_t kInitial[] =
#include "gi_initial_rgen.inc"
    ;
const uint32_t kInitialAovs[] =
#include "gi_initial_aovs_rgen.inc"
    ;
const uint32_t kTemporal[] =
#include "gi_temporal_rgen.inc"
    ;
const uint32_t kSpatial[] =
#include "gi_spatial_rgen.inc"
    ;
const uint32_t kShade[] =
#include "gi_shade_rgen.inc"
    ;
const uint32_t kFinalize[] =
#include "gi_finalize_comp.inc"
    ;
const uint32_t kBoilingFilter[] =
#include "gi_boiling_filter_comp.inc"
    ;
const uint32_t kShadowMiss[] =
#include "shadow_rmiss.inc"
    ;
const uint32_t kAlphaMask[] =
#include "alpha_mask_rahit.inc"
    ;

}  // namespace

RestirGiPass::RestirGiPass(const render::PassResources& resources) : m_resources(resources) {
  const auto bounds = resources.scene.scene().bounds();
  m_sceneDiagonal = bounds.valid() ? glm::length(bounds.extent()) : 1.0f;
}

RestirGiPass::~RestirGiPass() = default;

bool RestirGiPass::enabled(const render::RendererSettings& settings) const {
  return settings.direct.mode != DirectMode::Preview && settings.indirect.restirGiActive();
}

void RestirGiPass::allocate(VkCommandBuffer cmd) {
  const vk::Context& ctx = m_resources.ctx;
  const VkDeviceSize pixels = VkDeviceSize(m_resources.width()) * m_resources.height();
  {
    const vk::MemoryScope memory(ctx, vk::MemoryCategory::Reservoirs);
    m_reservoirs = vk::Buffer(ctx, pixels * shared::kGiReservoirSlices * sizeof(shared::PackedGiReservoir),
                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::DeviceLocal, "gi reservoirs");
  }
  const vk::MemoryScope memory(ctx, vk::MemoryCategory::FrameImages);
  const bool debug = m_resources.aovs.giDebug;  // else a 1 x 1 placeholder (render::AovImages)
  m_debug = vk::Image(ctx, debug ? m_resources.width() : 1, debug ? m_resources.height() : 1,
                      VK_FORMAT_R32G32B32A32_SFLOAT, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                      "gi debug");
  vk::transitionImage(cmd, m_debug.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);

  const VkShaderStageFlags stages = VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_COMPUTE_BIT;
  m_set = vk::DescriptorSet(ctx,
                            {
                                {shared::kGiBindingReservoirs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages},
                                {shared::kGiBindingLighting, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kGiBindingIndirect, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kGiBindingDirect, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kGiBindingDebug, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                            },
                            0, "restir gi");
  m_set.writeBuffer(shared::kGiBindingReservoirs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_reservoirs.handle());
  m_set.writeStorageImage(shared::kGiBindingLighting, m_resources.images.lighting().view());
  m_set.writeStorageImage(shared::kGiBindingIndirect, m_resources.images.indirect().view());
  m_set.writeStorageImage(shared::kGiBindingDirect, m_resources.images.direct().view());
  m_set.writeStorageImage(shared::kGiBindingDebug, m_debug.view());

  // Initial sampling traces paths: the path tracer's pipeline (bounce and shadow misses, the
  // G-buffer's hit group). Reuse and shading trace visibility rays only.
  // With the direct AOV's write only for a renderer that keeps that AOV (gi_initial.glsl).
  m_initial = makePathTracingPipeline(m_resources, m_resources.aovs.direct ? vk::spirv(kInitialAovs) : vk::spirv(kInitial),
                                      m_set.layout(), "gi initial");
  auto visibilityPipeline = [&](vk::SpirvCode raygen, const char* name) {
    vk::RayTracingPipelineDesc desc;
    desc.name = name;
    desc.raygen = raygen;
    desc.misses = {vk::spirv(kShadowMiss)};
    desc.hitGroups = {{vk::SpirvCode{}, vk::spirv(kAlphaMask)}};
    desc.setLayouts = m_resources.setLayouts(m_set.layout());
    desc.pushConstantBytes = sizeof(shared::RestirGiConstants);
    return std::make_unique<vk::RayTracingPipeline>(ctx, desc);
  };
  m_temporal = visibilityPipeline(vk::spirv(kTemporal), "gi temporal");
  m_spatial = visibilityPipeline(vk::spirv(kSpatial), "gi spatial");
  m_shade = visibilityPipeline(vk::spirv(kShade), "gi shade");
  m_finalize = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kFinalize), m_resources.setLayouts(m_set.layout()),
                                                     uint32_t(sizeof(shared::RestirGiConstants)), "gi finalize");
  m_boilingFilter = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kBoilingFilter),
                                                          m_resources.setLayouts(m_set.layout()),
                                                          uint32_t(sizeof(shared::RestirGiConstants)), "gi boiling filter");
}

shared::RestirGiConstants RestirGiPass::constants(const render::RendererSettings& settings, uint32_t frameIndex) const {
  const RestirGiSettings& s = settings.restirGi;
  shared::RestirGiConstants c{};
  c.lobes = settings.direct.lambertOnly ? shared::kLobeDiffuse : shared::kLobesAll;
  c.biasMode = s.bias == BiasMode::Unbiased ? shared::kGiUnbiased : shared::kGiBiased;
  c.frameIndex = frameIndex;
  c.temporalCap = s.temporalCap;
  c.depthThreshold = s.depthThreshold;
  c.normalThresholdCos = std::cos(glm::radians(s.normalThresholdDegrees));
  c.spatialNeighbors = std::min(s.spatialNeighbors, shared::kGiMaxSpatialNeighbors);
  c.spatialRadius = s.spatialRadiusPixels(m_resources.width());
  c.minDistance = s.minDistance * m_sceneDiagonal;
  c.minCosine = std::cos(glm::radians(s.grazingDegrees));
  c.maxJacobian = s.maxJacobian;
  c.minReuseRoughness = s.minReuseRoughness;
  c.disocclusionNeighbors = s.temporal() ? std::min(s.disocclusionNeighbors, shared::kGiMaxSpatialNeighbors) : 0u;
  // The filter drops light: the unbiased mode runs none, so it stays unbiased.
  c.boilingFilterStrength = s.bias == BiasMode::Unbiased ? 0.0f : std::clamp(s.boilingFilterStrength, 0.0f, 1.0f);
  return c;
}

void RestirGiPass::record(render::FrameContext& frame) {
  const VkCommandBuffer cmd = frame.cmd;
  if (!allocated()) allocate(cmd);
  const render::RendererSettings& settings = frame.settings;
  const uint32_t w = m_resources.width(), h = m_resources.height();
  const std::vector<VkDescriptorSet> sets = m_resources.sets(m_set.set());
  auto barrier = [&] {
    const VkPipelineStageFlags stage = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR;
    vk::memoryBarrier(cmd, stage, VK_ACCESS_SHADER_WRITE_BIT, stage, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  };

  shared::RestirGiConstants c = constants(settings, frame.frameIndex);
  {
    // The indirect pass's path (gi_initial.rgen traces it from the pixel, as indirect.rgen does),
    // then its raw samples weighed at their receivers (gi_finalize.comp): one scope, the initial
    // sampling.
    const auto scope = frame.timer.scope(cmd, "gi-initial");
    shared::PathTracingConstants p = indirectPathConstants(m_resources, frame);
    p.giOutputSlice = m_parity;
    m_initial->trace(cmd, sets, &p, sizeof(p), w, h);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    c.outputSlice = m_parity;
    const uint32_t groups = shared::kComputeGroupSize;
    m_finalize->dispatch(cmd, sets, &c, sizeof(c), (w + groups - 1) / groups, (h + groups - 1) / groups);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  }
  uint32_t slice = m_parity;  // restir_gi_io.h: the two slices by parity
  const bool temporal = settings.restirGi.temporal();
  if (frame.historyCut) m_historyValid = false;
  if (temporal) {
    const auto scope = frame.timer.scope(cmd, "gi-temporal");
    c.passSeed = shared::pcgHash(settings.seed + shared::kSeedGiTemporal);
    c.inputSlice = slice;
    c.historySlice = 1u - m_parity;
    c.historyValid = m_historyValid && m_resources.gbuffer.hasPrevious() ? 1u : 0u;
    c.outputSlice = m_parity;  // in place: each pixel reads its own initial reservoir before it writes
    m_temporal->trace(cmd, sets, &c, sizeof(c), w, h);
    barrier();
    slice = c.outputSlice;
    if (c.boilingFilterStrength > 0.0f) {
      // In place on the temporal output, in the same scope (RTXDI filters inside temporal reuse).
      vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_ACCESS_SHADER_WRITE_BIT,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
      c.inputSlice = c.outputSlice = slice;
      const uint32_t groups = shared::kBoilingFilterGroupSize;
      m_boilingFilter->dispatch(cmd, sets, &c, sizeof(c), (w + groups - 1) / groups, (h + groups - 1) / groups);
      vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                        VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    }
  }
  if (settings.restirGi.spatial()) {
    const auto scope = frame.timer.scope(cmd, "gi-spatial");
    c.passSeed = shared::pcgHash(settings.seed + shared::kSeedGiSpatial);
    c.inputSlice = slice;
    c.outputSlice = 1u - m_parity;  // last frame's history, read by now
    m_spatial->trace(cmd, sets, &c, sizeof(c), w, h);
    barrier();
    slice = c.outputSlice;
  }
  {
    const auto scope = frame.timer.scope(cmd, "gi-shade");
    c.inputSlice = slice;
    m_shade->trace(cmd, sets, &c, sizeof(c), w, h);
  }
  m_historyValid = temporal;
  m_parity ^= 1u;
}

}  // namespace restir::passes
