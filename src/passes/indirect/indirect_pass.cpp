// Indirect pass: emitter lookup, shared path-tracing resources, and the per-frame trace.
#include "passes/indirect/indirect_pass.h"

#include <fmt/format.h>

#include "core/error.h"

namespace restir::passes {
namespace {

const uint32_t kIndirect[] =
#include "indirect_rgen.inc"
    ;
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

std::vector<uint32_t> buildEmitterLookup(const scene::Scene& scene, const std::vector<uint32_t>& tlasInstances,
                                         const scene::LightList& lights) {
  using shared::kNoEmitter;
  // TLAS index of each scene instance.
  std::vector<uint32_t> tlasOf(scene.instances.size(), kNoEmitter);
  for (uint32_t t = 0; t < tlasInstances.size(); ++t) tlasOf.at(tlasInstances[t]) = t;
  std::vector<uint32_t> lookup(std::max<size_t>(tlasInstances.size(), 1), kNoEmitter);
  // The light list keeps the emissive triangles in order and drops those of zero area (the
  // same test as buildLightList), so light index = position among the kept ones.
  uint32_t light = 0;
  for (const scene::EmissiveTriangle& tri : scene.emissiveTriangles) {
    if (!(tri.area() > 0.0f)) continue;
    const uint32_t index = light++;
    if (tri.instance >= tlasOf.size() || tlasOf[tri.instance] == kNoEmitter) continue;
    const uint32_t t = tlasOf[tri.instance];
    const scene::Mesh& mesh = scene.meshes.at(scene.instances[tri.instance].mesh);
    if (lookup[t] == kNoEmitter) {
      lookup[t] = uint32_t(lookup.size());
      lookup.resize(lookup.size() + mesh.primitives.size(), kNoEmitter);
    }
    const uint32_t geometrySlot = lookup[t] + tri.primitive;
    if (lookup[geometrySlot] == kNoEmitter) {
      const uint32_t triangles = uint32_t(mesh.primitives.at(tri.primitive).triangleCount());
      lookup[geometrySlot] = uint32_t(lookup.size());
      lookup.resize(lookup.size() + triangles, kNoEmitter);
    }
    lookup.at(size_t(lookup[geometrySlot]) + tri.triangle) = index;
  }
  if (light != lights.triangleCount) {
    throw Error(fmt::format("emitter lookup: {} emissive triangles with area, but the light list has {}", light,
                            lights.triangleCount));
  }
  return lookup;
}

PathTracingResources::PathTracingResources(const vk::Context& ctx, const render::GpuScene& scene,
                                           const DirectLightingPass& direct)
    : m_ctx(ctx), m_scene(scene), m_direct(direct) {
  const std::vector<uint32_t> lookup = buildEmitterLookup(scene.scene(), scene.tlasInstances(), direct.lights());
  m_emitters = vk::uploadBuffer(ctx, lookup.data(), lookup.size() * sizeof(uint32_t),
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "emitter lookup");
}

vk::DescriptorSet PathTracingResources::makeSet(const std::string& name) const {
  const VkShaderStageFlags stages = VK_SHADER_STAGE_RAYGEN_BIT_KHR;
  vk::DescriptorSet set(m_ctx,
                        {
                            {shared::kPathBindingLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages},
                            {shared::kPathBindingAlias, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages},
                            {shared::kPathBindingEmitters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages},
                            {shared::kPathBindingImage0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                            {shared::kPathBindingImage1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                            {shared::kPathBindingImage2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages},
                        },
                        0, name);
  set.writeBuffer(shared::kPathBindingLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_direct.lightBuffer().handle());
  set.writeBuffer(shared::kPathBindingAlias, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_direct.aliasBuffer().handle());
  set.writeBuffer(shared::kPathBindingEmitters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_emitters.handle());
  return set;
}

std::unique_ptr<vk::RayTracingPipeline> PathTracingResources::makePipeline(vk::SpirvCode raygen,
                                                                           VkDescriptorSetLayout gbufferLayout,
                                                                           VkDescriptorSetLayout set2Layout,
                                                                           const char* name) const {
  vk::RayTracingPipelineDesc desc;
  desc.name = name;
  desc.raygen = raygen;
  desc.misses = {vk::spirv(kBounceMiss), vk::spirv(kShadowMiss)};  // kPathMissBounce, kPathMissShadow
  desc.hitGroups = {{vk::spirv(kClosestHit), vk::spirv(kAlphaMask)}};
  desc.setLayouts = {m_scene.layout(), gbufferLayout, set2Layout};
  desc.pushConstantBytes = sizeof(shared::PathTracingConstants);
  desc.maxRecursionDepth = 1;  // the bounce loop is iterative in the raygen shader
  return std::make_unique<vk::RayTracingPipeline>(m_ctx, desc);
}

shared::PathTracingConstants PathTracingResources::baseConstants(uint32_t lobes) const {
  shared::PathTracingConstants c{};
  const scene::LightList& lights = m_direct.lights();
  c.lightCount = uint32_t(lights.lights.size());
  c.source = lights.powerTable.empty() ? shared::kSourceUniform : shared::kSourcePower;
  c.candidates = 1;
  c.lobes = lobes;
  c.environmentLight = lights.environmentIndex;
  c.directMisSource = shared::kInvalidLight;
  return c;
}

IndirectPass::IndirectPass(const vk::Context& ctx, const render::GpuScene& scene, const GBufferPass& gbuffer,
                           const DirectLightingPass& direct, const vk::Image& lighting)
    : m_gbuffer(gbuffer), m_scene(scene), m_resources(ctx, scene, direct) {
  m_indirect = vk::Image(ctx, gbuffer.width(), gbuffer.height(), VK_FORMAT_R32G32B32A32_SFLOAT,
                         VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                         "indirect");
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vk::transitionImage(cmd, m_indirect.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
  });
  m_set = m_resources.makeSet("indirect");
  m_set.writeStorageImage(shared::kPathBindingImage0, lighting.view());
  m_set.writeStorageImage(shared::kPathBindingImage1, m_indirect.view());
  m_set.writeStorageImage(shared::kPathBindingImage2, direct.directImage().view());
  m_pipeline = m_resources.makePipeline(vk::spirv(kIndirect), gbuffer.setLayout(), m_set.layout(), "indirect");
}

IndirectPass::~IndirectPass() = default;

void IndirectPass::record(VkCommandBuffer cmd, uint32_t frameIndex, const IndirectSettings& settings, uint32_t lobes,
                          uint32_t seed, uint32_t directMisSource, float directMisBoost) {
  if (!settings.active()) {
    if (!m_cleared) {
      const VkClearColorValue black{{0.0f, 0.0f, 0.0f, 1.0f}};
      const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      vkCmdClearColorImage(cmd, m_indirect.handle(), VK_IMAGE_LAYOUT_GENERAL, &black, 1, &range);
      vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
      m_cleared = true;
    }
    return;
  }
  m_cleared = false;
  shared::PathTracingConstants c = m_resources.baseConstants(lobes);
  c.candidates = std::max(1u, settings.candidates);
  c.maxBounces = settings.bounces;
  c.rrStart = std::max(2u, settings.rrStart);
  c.clampMax = settings.clamp;
  c.frameIndex = frameIndex;
  c.seed = seed;
  c.directMisSource = directMisSource;
  c.directMisBoost = directMisBoost;
  m_pipeline->trace(cmd, {m_scene.set(), m_gbuffer.currentSet(), m_set.set()}, &c, sizeof(c), m_gbuffer.width(),
                    m_gbuffer.height());
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_ACCESS_SHADER_WRITE_BIT,
                    VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT |
                        VK_PIPELINE_STAGE_TRANSFER_BIT,
                    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT);
}

}  // namespace restir::passes
