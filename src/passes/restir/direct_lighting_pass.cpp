// Direct lighting: light buffer upload, pipelines, and the per-frame stage sequence.
#include "passes/restir/direct_lighting_pass.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

#include "frame/renderer_settings.h"
#include "shared/brdf.h"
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
  const VkDeviceSize pixels = VkDeviceSize(resources.width()) * resources.height();
  m_reservoirs = vk::Buffer(ctx, pixels * shared::kReservoirSlices * sizeof(shared::PackedReservoir),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                            vk::MemoryUsage::DeviceLocal, "reservoirs");
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  m_debug = vk::Image(ctx, resources.width(), resources.height(), VK_FORMAT_R32G32B32A32_SFLOAT, usage, "direct debug");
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
  m_set.writeBuffer(shared::kLightBindingReservoirs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_reservoirs.handle());
  m_set.writeStorageImage(shared::kLightBindingLighting, resources.images.lighting().view());
  m_set.writeStorageImage(shared::kLightBindingDebug, m_debug.view());
  m_set.writeStorageImage(shared::kLightBindingDirect, resources.images.direct().view());
  // Light tiles: sized for the defaults; a larger request at record time is an error.
  m_tileCapacity = 128 * 1024;
  m_tiles = vk::Buffer(ctx, VkDeviceSize(m_tileCapacity) * sizeof(shared::PresampledLight),
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::DeviceLocal, "light tiles");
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
  c.temporalCap = s.temporalCap;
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
  const std::vector<VkDescriptorSet> sets = m_resources.sets(m_set.set());
  shared::DirectLightingConstants c = constants(frame.frameIndex, settings, frame.directMis);
  const bool traceReuse = c.biasMode == shared::kBiasUnbiased && c.visibilityReuse != 0u;

  // Presampling pays off only when several candidates are drawn per pixel.
  if (settings.useLightTiles(c.lightCount) && c.candidates > 1 && c.lightCount > 0) {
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
    c.outputSlice = shared::kSliceInitial;
    m_initial->trace(cmd, sets, &c, sizeof(c), w, h);
    barrier(cmd);
  }
  uint32_t slice = shared::kSliceInitial;

  const bool temporal = settings.temporal();
  uint32_t nextHistory = slice;
  if (temporal) {
    const auto scope = timer.scope(cmd, "temporal");
    c.passSeed = shared::kSeedTemporal;
    c.inputSlice = slice;
    c.historySlice = m_historySlice;
    c.historyValid = m_historyValid && m_resources.gbuffer.hasPrevious() ? 1u : 0u;
    c.outputSlice = m_parity ? shared::kSliceTemporal1 : shared::kSliceTemporal0;
    if (traceReuse) {
      m_temporalVisibility->trace(cmd, sets, &c, sizeof(c), w, h);
    } else {
      m_temporal->dispatch(cmd, sets, &c, sizeof(c), groupsX, groupsY);
    }
    barrier(cmd);
    if (c.boilingFilterStrength > 0.0f) {
      c.inputSlice = c.outputSlice;
      const uint32_t boilX = (w + shared::kBoilingFilterGroupSize - 1) / shared::kBoilingFilterGroupSize;
      const uint32_t boilY = (h + shared::kBoilingFilterGroupSize - 1) / shared::kBoilingFilterGroupSize;
      m_boilingFilter->dispatch(cmd, sets, &c, sizeof(c), boilX, boilY);
      barrier(cmd);
    }
    slice = c.outputSlice;
    nextHistory = slice;
  }
  if (settings.spatial()) {
    const auto scope = timer.scope(cmd, "spatial");
    for (uint32_t i = 0; i < std::max(1u, settings.spatialIterations); ++i) {
      c.passSeed = shared::kSeedSpatial0 + i;
      c.inputSlice = slice;
      c.outputSlice = (i % 2) ? shared::kSliceSpatial1 : shared::kSliceSpatial0;
      if (traceReuse) {
        m_spatialVisibility->trace(cmd, sets, &c, sizeof(c), w, h);
      } else {
        m_spatial->dispatch(cmd, sets, &c, sizeof(c), groupsX, groupsY);
      }
      barrier(cmd);
      slice = c.outputSlice;
    }
    if (settings.spatialFeedback) nextHistory = slice;
  }

  {
    const auto scope = timer.scope(cmd, "shade");
    c.passSeed = shared::kSeedShade;
    c.inputSlice = slice;
    m_shade->trace(cmd, sets, &c, sizeof(c), w, h);
  }

  m_historyValid = temporal;
  m_historySlice = nextHistory;
  m_parity ^= 1u;
}

}  // namespace restir::passes
