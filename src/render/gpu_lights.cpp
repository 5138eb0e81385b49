// Light records, power alias table and emitter lookup on the GPU (gpu_lights.h).
#include "render/gpu_lights.h"

#include <algorithm>
#include <cstring>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "passes/indirect/indirect_io.h"
#include "shared/light_packing.h"
#include "shared/reservoir.h"
#include "vk/check.h"

namespace restir::render {
namespace {

// Copies `bytes` to `offset` (bytes) of an existing device-local buffer (made by vk::uploadBuffer,
// so it has TRANSFER_DST) through a staging buffer, and waits.
void overwriteBuffer(const vk::Context& ctx, const vk::Buffer& buffer, const void* data, VkDeviceSize bytes,
                     VkDeviceSize offset = 0) {
  vk::Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload, "environment update");
  std::memcpy(staging.mapped(), data, bytes);
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cmd, staging.handle(), buffer.handle(), 1, &region);
  });
}

// Fills an RGBA32F image (in SHADER_READ_ONLY_OPTIMAL, left so) with the map's texels.
void uploadTexels(const vk::Context& ctx, const vk::Image& image, const std::vector<glm::vec3>& texels,
                  VkImageLayout from) {
  const VkDeviceSize bytes = VkDeviceSize(texels.size()) * 4u * sizeof(float);
  vk::Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload, "environment staging");
  auto* rgba = static_cast<float*>(staging.mapped());
  for (size_t i = 0; i < texels.size(); ++i) {
    rgba[4 * i + 0] = texels[i].x;
    rgba[4 * i + 1] = texels[i].y;
    rgba[4 * i + 2] = texels[i].z;
    rgba[4 * i + 3] = 1.0f;
  }
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vk::transitionImage(cmd, image.handle(), from, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {image.width(), image.height(), 1};
    vkCmdCopyBufferToImage(cmd, staging.handle(), image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    vk::transitionImage(cmd, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                        VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  });
}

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

GpuLights::GpuLights(const vk::Context& ctx, const scene::Scene& scene, const std::vector<uint32_t>& tlasInstances)
    : m_list(scene::buildLightList(scene)), m_ctx(ctx) {
  if (m_list.lights.size() > shared::kMaxReservoirLights) {
    throw Error(fmt::format("{}: {} lights; at most {} are supported (reservoirs keep a {}-bit light index)",
                            scene.source, m_list.lights.size(), shared::kMaxReservoirLights,
                            shared::kReservoirLightBits));
  }
  // Buffers need at least one element even when the scene has no lights.
  std::vector<shared::LightRecord> lights = m_list.lights;
  if (lights.empty()) lights.push_back(shared::LightRecord{});
  std::vector<shared::AliasEntry> alias = m_list.powerTable;
  if (alias.empty()) alias.push_back(shared::AliasEntry{});
  m_records = vk::uploadBuffer(ctx, lights.data(), lights.size() * sizeof(lights[0]), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                               "lights");
  std::vector<shared::CompactLight> compact(lights.size());
  for (size_t i = 0; i < lights.size(); ++i) compact[i] = shared::compactLightFromRecord(lights[i]);
  m_compact = vk::uploadBuffer(ctx, compact.data(), compact.size() * sizeof(compact[0]),
                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "compact lights");
  m_alias = vk::uploadBuffer(ctx, alias.data(), alias.size() * sizeof(alias[0]), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                             "light alias table");
  const std::vector<uint32_t> lookup = buildEmitterLookup(scene, tlasInstances, m_list);
  m_emitters = vk::uploadBuffer(ctx, lookup.data(), lookup.size() * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                "emitter lookup");

  // ---- The environment map -------------------------------------------------------------------
  // A constant (or absent) environment is a 1x1 map: the shaders have no special case, and its
  // density is exactly the uniform sphere's 1 / (4 pi).
  std::optional<scene::EnvironmentMap> constant;
  const scene::EnvironmentMap* map = scene.environmentMap.get();
  m_map = scene.environmentMap;
  if (!map) map = &constant.emplace(1u, 1u, std::vector<glm::vec3>{scene.environment}, "constant environment");
  constexpr VkFormat kFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
  VkFormatProperties props{};
  vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), kFormat, &props);
  if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT)) {
    throw Error(fmt::format("{}: this device cannot filter RGBA32F textures (needed for environment maps)", map->name()));
  }
  const uint32_t width = map->width(), height = map->height();
  m_environmentImage = vk::Image(ctx, width, height, kFormat, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                 "environment map");
  uploadTexels(ctx, m_environmentImage, map->texels(), VK_IMAGE_LAYOUT_UNDEFINED);
  // The lookup environmentBilinearTaps describes (shared/environment.h): texel centres at
  // (x + 1/2) / width, wrapping in u, clamped in v, no mipmaps.
  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.magFilter = VK_FILTER_LINEAR;
  info.minFilter = VK_FILTER_LINEAR;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  info.addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  info.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.maxLod = 0.0f;
  vk::check(vkCreateSampler(ctx.device(), &info, nullptr, &m_environmentSampler), "vkCreateSampler");
  std::vector<shared::AliasEntry> texelTable = map->aliasTable();
  if (scene.environmentSampling == scene::EnvironmentSampling::Uniform && !texelTable.empty()) {
    // Texel weights = solid angle: P_i / Omega_i = 1 / (4 pi) everywhere, the uniform sphere.
    std::vector<float> solidAngles(size_t(width) * height);
    for (uint32_t y = 0; y < height; ++y) {
      const float omega = shared::environmentTexelSolidAngle(width, height, y);
      for (uint32_t x = 0; x < width; ++x) solidAngles[size_t(y) * width + x] = omega;
    }
    texelTable = scene::buildAliasTable(solidAngles);
  }
  if (texelTable.empty()) texelTable.push_back(shared::AliasEntry{});  // a black map: never sampled
  m_environmentAlias = vk::uploadBuffer(ctx, texelTable.data(), texelTable.size() * sizeof(texelTable[0]),
                                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "environment alias table");
  const shared::EnvironmentMapInfo mapInfo = map->info();
  m_environmentInfo = vk::uploadBuffer(ctx, &mapInfo, sizeof(mapInfo), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                       "environment info");
}

bool GpuLights::updateEnvironment(const scene::Scene& scene) {
  if (scene.environmentMap != m_map) return false;  // another map: new texels and tables
  const std::optional<shared::LightRecord> record = scene::environmentLight(scene);
  if (record.has_value() != (m_list.environmentIndex != shared::kInvalidLight)) return false;
  if (record) {
    const uint32_t index = m_list.environmentIndex;
    m_list.lights[index] = *record;
    m_list.power[index] = shared::lightPower(*record, scene::lightCrossSection(scene));
    m_list.powerTable = scene::buildAliasTable(m_list.power);  // the same length: every light as before
    overwriteBuffer(m_ctx, m_records, m_list.lights.data(), m_list.lights.size() * sizeof(m_list.lights[0]));
    const shared::CompactLight compact = shared::compactLightFromRecord(*record);
    overwriteBuffer(m_ctx, m_compact, &compact, sizeof(compact), VkDeviceSize(index) * sizeof(compact));
    overwriteBuffer(m_ctx, m_alias, m_list.powerTable.data(), m_list.powerTable.size() * sizeof(m_list.powerTable[0]));
  }
  if (m_map) {
    const shared::EnvironmentMapInfo info = m_map->info();
    overwriteBuffer(m_ctx, m_environmentInfo, &info, sizeof(info));
  } else {
    // The constant form's radiance (already x intensity) is its one texel; its info holds no scale.
    uploadTexels(m_ctx, m_environmentImage, {scene.environment}, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  }
  return true;
}

GpuLights::~GpuLights() {
  if (m_environmentSampler != VK_NULL_HANDLE) vkDestroySampler(m_ctx.device(), m_environmentSampler, nullptr);
}

}  // namespace restir::render
