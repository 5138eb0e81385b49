// Direct lighting: light buffer upload, pipelines, and the per-frame stage sequence.
#include "passes/restir/direct_lighting_pass.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

#include "frame/renderer_settings.h"
#include "shared/brdf.h"
#include "shared/resampling.h"
#include "shared/reservoir.h"
#include "shared/rng.h"

namespace restir::passes {
namespace {

const uint32_t kInitial[] =
#include "initial_rgen.inc"
    ;
const uint32_t kShade[] =
#include "shade_rgen.inc"
    ;
const uint32_t kTemporalVisibility[] =
#include "temporal_visibility_rgen.inc"
    ;
const uint32_t kSpatialVisibility[] =
#include "spatial_visibility_rgen.inc"
    ;
const uint32_t kTemporal[] =
#include "temporal_comp.inc"
    ;
const uint32_t kSpatial[] =
#include "spatial_comp.inc"
    ;
const uint32_t kPresample[] =
#include "presample_comp.inc"
    ;
const uint32_t kBoilingFilter[] =
#include "boiling_filter_comp.inc"
    ;
const uint32_t kShadowMiss[] =
#include "shadow_rmiss.inc"
    ;
const uint32_t kAlphaMask[] =
#include "alpha_mask_rahit.inc"
    ;

}  // namespace

DirectLightingPass::DirectLightingPass(const render::PassResources& resources) : m_resources(resources) {
  const vk::Context& ctx = resources.ctx;
  const vk::MemoryScope memory(ctx, vk::MemoryCategory::Reservoirs);
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  const bool debug = resources.aovs.directDebug;
  {
    const vk::MemoryScope aov(ctx, vk::MemoryCategory::FrameImages);
    m_debug = vk::Image(ctx, debug ? resources.width() : 1, debug ? resources.height() : 1,
                        VK_FORMAT_R32G32B32A32_SFLOAT, usage, "direct debug");
  }
  // GENERAL and black from the start: with --direct preview this pass never records, and the
  // shadowed / reservoir AOVs read the image as it is.
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    const VkClearColorValue black{};
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vk::transitionImage(cmd, m_debug.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    vkCmdClearColorImage(cmd, m_debug.handle(), VK_IMAGE_LAYOUT_GENERAL, &black, 1, &range);
  });

  const VkShaderStageFlags stages = VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_COMPUTE_BIT;
  m_set = vk::DescriptorSet(ctx,
                            {
                                {shared::kLightBindingReservoirs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages},
                                {shared::kLightBindingLighting, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kLightBindingDebug, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kLightBindingDirect, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                                {shared::kLightBindingTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages},
                                {shared::kLightBindingCompactLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages},
                            },
                            0, "direct lighting");
  m_set.writeStorageImage(shared::kLightBindingLighting, resources.images.lighting().view());
  m_set.writeStorageImage(shared::kLightBindingDebug, m_debug.view());
  m_set.writeStorageImage(shared::kLightBindingDirect, resources.images.direct().view());
  // Light tiles: one placeholder entry until a frame presamples (most scenes have too few lights
  // for it: DirectLightingSettings::useLightTiles), then sized for the defaults.
  m_tiles = vk::Buffer(ctx, sizeof(shared::PresampledLight), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                       vk::MemoryUsage::DeviceLocal, "light tiles");
  m_set.writeBuffer(shared::kLightBindingTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_tiles.handle());
  m_set.writeBuffer(shared::kLightBindingCompactLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    resources.scene.lights().compactRecords().handle());

  const std::vector<VkDescriptorSetLayout> layouts = resources.setLayouts(m_set.layout());
  auto rtPipeline = [&](vk::SpirvCode raygen, const char* name) {
    vk::RayTracingPipelineDesc desc;
    desc.name = name;
    desc.raygen = raygen;
    desc.misses = {vk::spirv(kShadowMiss)};
    desc.hitGroups = {{vk::SpirvCode{}, vk::spirv(kAlphaMask)}};
    desc.setLayouts = layouts;
    desc.pushConstantBytes = sizeof(shared::DirectLightingConstants);
    return std::make_unique<vk::RayTracingPipeline>(ctx, desc);
  };
  m_initial = rtPipeline(vk::spirv(kInitial), "restir initial");
  m_shade = rtPipeline(vk::spirv(kShade), "restir shade");
  m_temporalVisibility = rtPipeline(vk::spirv(kTemporalVisibility), "restir temporal (visibility)");
  m_spatialVisibility = rtPipeline(vk::spirv(kSpatialVisibility), "restir spatial (visibility)");
  m_temporal = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kTemporal), layouts,
                                                     uint32_t(sizeof(shared::DirectLightingConstants)), "restir temporal");
  m_spatial = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kSpatial), layouts,
                                                    uint32_t(sizeof(shared::DirectLightingConstants)), "restir spatial");
  m_presample = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kPresample), layouts,
                                                      uint32_t(sizeof(shared::DirectLightingConstants)),
                                                      "restir presample");
  m_boilingFilter = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kBoilingFilter), layouts,
                                                          uint32_t(sizeof(shared::DirectLightingConstants)),
                                                          "restir boiling filter");
}

DirectLightingPass::~DirectLightingPass() = default;

bool DirectLightingPass::enabled(const render::RendererSettings& settings) const {
  return settings.direct.mode != DirectMode::Preview;
}

shared::DirectLightingConstants DirectLightingPass::constants(uint32_t frameIndex, const DirectLightingSettings& s,
                                                              const render::DirectMis& mis) const {
  shared::DirectLightingConstants c{};
  c.lightCount = m_resources.scene.lights().count();
  c.candidates = s.effectiveCandidates();
  c.source = s.sourceDistribution(m_resources.scene.lights().hasPowerTable());
  c.visibilityReuse = s.visibilityReuse && s.mode == DirectMode::Restir ? 1u : 0u;
  c.biasMode = s.bias == BiasMode::Unbiased ? shared::kBiasUnbiased : shared::kBiasBiased;
  c.finalVisibilityAge = s.finalVisibilityReuse && s.mode == DirectMode::Restir && s.bias == BiasMode::Biased
                             ? std::min(s.finalVisibilityMaxAge, shared::kVisibilityMaxAge)
                             : shared::kFinalVisibilityOff;
  c.temporalCap = s.temporalCap;
  c.temporalSearch = std::min(s.temporalSearch, shared::kMaxTemporalSearch);
  c.depthThreshold = s.depthThreshold;
  c.normalThresholdCos = std::cos(glm::radians(s.normalThresholdDegrees));
  c.spatialNeighbors = std::min(s.spatialNeighbors, shared::kMaxSpatialNeighbors);
  c.spatialRadius = s.spatialRadiusPixels(m_resources.width());
  c.neighborPattern = s.neighborPattern == NeighborPattern::Spiral ? shared::kNeighborPatternSpiral
                                                                  : shared::kNeighborPatternRandom;
  c.disocclusionNeighbors = s.temporal() ? std::min(s.disocclusionNeighbors, shared::kMaxSpatialNeighbors) : 0u;
  c.materialThreshold = s.materialThreshold;
  c.boilingFilterStrength = std::clamp(s.boilingFilterStrength, 0.0f, 1.0f);
  c.neighborConfidence = std::clamp(s.neighborConfidence, 1e-3f, 1.0f);
  c.temporalMis = s.temporalMis == TemporalMis::Balance ? shared::kTemporalMisBalance : shared::kTemporalMisConfidence;
  c.lobes = s.lambertOnly ? shared::kLobeDiffuse : shared::kLobesAll;
  c.bsdfMis = mis.enabled ? 1u : 0u;
  c.misLightBoost = mis.lightBoost;
  c.frameIndex = frameIndex;
  return c;
}

void DirectLightingPass::ensureSlices(uint32_t slices) {
  if (slices <= m_slices) return;
  // The previous frame has finished (the Renderer waits for each), so the old buffer is idle.
  const vk::MemoryScope memory(m_resources.ctx, vk::MemoryCategory::Reservoirs);
  const VkDeviceSize pixels = VkDeviceSize(m_resources.width()) * m_resources.height();
  m_reservoirs = vk::Buffer(m_resources.ctx, pixels * slices * sizeof(shared::PackedReservoir),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                            vk::MemoryUsage::DeviceLocal, "reservoirs");
  m_set.writeBuffer(shared::kLightBindingReservoirs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_reservoirs.handle());
  m_slices = slices;
  m_historyValid = false;
  m_historySlice = ReservoirSlicePlan::kNone;
}

void DirectLightingPass::barrier(VkCommandBuffer cmd) const {
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
  vk::memoryBarrier(cmd, stages, VK_ACCESS_SHADER_WRITE_BIT, stages | VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT);
}

void DirectLightingPass::record(render::FrameContext& frame) {
  const VkCommandBuffer cmd = frame.cmd;
  const DirectLightingSettings& settings = frame.settings.direct;
  render::GpuTimer& timer = frame.timer;
  const uint32_t w = m_resources.width(), h = m_resources.height();
  const uint32_t groupsX = (w + shared::kComputeGroupSize - 1) / shared::kComputeGroupSize;
  const uint32_t groupsY = (h + shared::kComputeGroupSize - 1) / shared::kComputeGroupSize;
  shared::DirectLightingConstants c = constants(frame.frameIndex, settings, frame.directMis);
  const bool temporal = settings.temporal();
  const bool boiling = temporal && c.boilingFilterStrength > 0.0f;
  // Shade reads the initial reservoirs only for the debug AOV (an occluded initial pick).
  const bool debugInitial = c.visibilityReuse != 0u && m_resources.aovs.directDebug;
  const uint32_t iterations = settings.spatial() ? std::max(1u, settings.spatialIterations) : 0u;
  const bool keepInitial = boiling || debugInitial;
  // Sized for every frame of these settings at once, so that only a settings change grows it
  // (which drops the history).
  ensureSlices(reservoirSlicesNeeded(temporal, keepInitial, iterations, settings.spatialFeedback));
  const uint32_t history = m_historyValid ? m_historySlice : ReservoirSlicePlan::kNone;
  ReservoirSlicePlan plan = planReservoirSlices(history, temporal, keepInitial, iterations, settings.spatialFeedback);
  if (plan.slices > m_slices) {  // a history left by other settings: start without it
    ensureSlices(plan.slices);
    plan = planReservoirSlices(ReservoirSlicePlan::kNone, temporal, keepInitial, iterations, settings.spatialFeedback);
  }
  c.initialSlice = plan.initial;
  const bool traceReuse = c.biasMode == shared::kBiasUnbiased && c.visibilityReuse != 0u;

  // Presampling pays off only when several candidates are drawn per pixel.
  const bool presample = settings.useLightTiles(c.lightCount) && c.candidates > 1 && c.lightCount > 0;
  if (presample && m_tileCapacity == 0) {
    // Sized for the defaults; a larger request is an error. Before the set is bound this frame.
    const vk::MemoryScope memory(m_resources.ctx, vk::MemoryCategory::Reservoirs);
    m_tileCapacity = 128 * 1024;
    m_tiles = vk::Buffer(m_resources.ctx, VkDeviceSize(m_tileCapacity) * sizeof(shared::PresampledLight),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::DeviceLocal, "light tiles");
    m_set.writeBuffer(shared::kLightBindingTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_tiles.handle());
  }
  // After ensureSlices and the tiles: the set may have been rewritten.
  const std::vector<VkDescriptorSet> sets = m_resources.sets(m_set.set());
  if (presample) {
    const uint32_t entries = std::max(1u, settings.lightTileCount) * std::max(1u, settings.lightTileSize);
    if (entries > m_tileCapacity) {
      throw Error(fmt::format("--light-tiles: {} x {} entries exceed the {} allocated", settings.lightTileCount,
                              settings.lightTileSize, m_tileCapacity), 2);
    }
    c.lightTileCount = std::max(1u, settings.lightTileCount);
    c.lightTileSize = std::max(1u, settings.lightTileSize);
    const auto scope = timer.scope(cmd, "presample");
    c.passSeed = shared::kSeedPresample;
    m_presample->dispatch(cmd, sets, &c, sizeof(c), (entries + shared::kPresampleGroupSize - 1) / shared::kPresampleGroupSize, 1);
    barrier(cmd);
  }

  {
    const auto scope = timer.scope(cmd, "initial");
    c.passSeed = shared::kSeedInitial;
    c.outputSlice = plan.initial;
    m_initial->trace(cmd, sets, &c, sizeof(c), w, h);
    barrier(cmd);
  }

  if (temporal) {
    const auto scope = timer.scope(cmd, "temporal");
    c.passSeed = shared::kSeedTemporal;
    c.inputSlice = plan.initial;
    c.historySlice = m_historyValid ? m_historySlice : 0u;
    c.historyValid = m_historyValid && m_resources.gbuffer.hasPrevious() ? 1u : 0u;
    c.outputSlice = plan.temporal;
    if (traceReuse) {
      m_temporalVisibility->trace(cmd, sets, &c, sizeof(c), w, h);
    } else {
      m_temporal->dispatch(cmd, sets, &c, sizeof(c), groupsX, groupsY);
    }
    barrier(cmd);
    if (boiling) {
      c.inputSlice = c.outputSlice;
      const uint32_t boilX = (w + shared::kBoilingFilterGroupSize - 1) / shared::kBoilingFilterGroupSize;
      const uint32_t boilY = (h + shared::kBoilingFilterGroupSize - 1) / shared::kBoilingFilterGroupSize;
      m_boilingFilter->dispatch(cmd, sets, &c, sizeof(c), boilX, boilY);
      barrier(cmd);
    }
  }
  if (plan.spatialIterations > 0) {
    const auto scope = timer.scope(cmd, "spatial");
    uint32_t slice = temporal ? plan.temporal : plan.initial;
    for (uint32_t i = 0; i < plan.spatialIterations; ++i) {
      c.passSeed = shared::kSeedSpatial0 + i;
      c.inputSlice = slice;
      c.outputSlice = plan.spatial[i];
      if (traceReuse) {
        m_spatialVisibility->trace(cmd, sets, &c, sizeof(c), w, h);
      } else {
        m_spatial->dispatch(cmd, sets, &c, sizeof(c), groupsX, groupsY);
      }
      barrier(cmd);
      slice = c.outputSlice;
    }
  }

  {
    const auto scope = timer.scope(cmd, "shade");
    c.passSeed = shared::kSeedShade;
    c.inputSlice = plan.shade;
    // Where shade keeps the visibility it learns: next frame's history (kNoReservoirSlice without
    // temporal reuse: then only this frame's initial ray is reused).
    c.historySlice = plan.nextHistory;
    m_shade->trace(cmd, sets, &c, sizeof(c), w, h);
  }

  m_historyValid = temporal;
  m_historySlice = plan.nextHistory;
}

}  // namespace restir::passes
