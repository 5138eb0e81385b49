// Uploads a scene::Scene and builds its acceleration structures.
#include "render/gpu_scene.h"

#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"
#include "shared/bindings.h"
#include "shared/ray_counters.h"
#include "vk/check.h"

namespace restir::render {
namespace {

using shared::GeometryRecord;
using shared::InstanceRecord;

VkSamplerAddressMode addressMode(scene::Sampler::Wrap wrap) {
  switch (wrap) {
    case scene::Sampler::Wrap::MirroredRepeat: return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
    case scene::Sampler::Wrap::ClampToEdge: return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    default: return VK_SAMPLER_ADDRESS_MODE_REPEAT;
  }
}

VkFilter filter(scene::Sampler::Filter f) {
  return f == scene::Sampler::Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
}

VkTransformMatrixKHR toVk(const glm::mat4& m) {
  VkTransformMatrixKHR t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) t.matrix[r][c] = m[c][r];  // glm is column-major
  }
  return t;
}

}  // namespace

GpuScene::GpuScene(const vk::Context& ctx, const scene::Scene& scene) : m_ctx(ctx), m_scene(scene) {
  const vk::MemoryScope memory(ctx, vk::MemoryCategory::SceneGeometry);
  // ---- Geometry: all primitives in one vertex and one index buffer -------------------------
  uint64_t vertexCount = 0, indexCount = 0;
  for (const auto& mesh : scene.meshes) {
    for (const auto& prim : mesh.primitives) {
      vertexCount += prim.vertices.size();
      indexCount += prim.indices.size();
    }
  }
  std::vector<shared::Vertex> vertices;
  std::vector<uint32_t> indices;
  vertices.reserve(vertexCount);
  indices.reserve(indexCount);
  struct PrimRange {
    VkDeviceSize vertexOffset, indexOffset;
    uint32_t vertexCount, triangleCount, material;
  };
  std::vector<std::vector<PrimRange>> ranges(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    for (const auto& prim : scene.meshes[m].primitives) {
      if (prim.material >= scene.materials.size()) {
        throw Error(fmt::format("{}: primitive material {} out of range", scene.source, prim.material));
      }
      ranges[m].push_back({vertices.size() * sizeof(shared::Vertex), indices.size() * sizeof(uint32_t),
                           uint32_t(prim.vertices.size()), uint32_t(prim.triangleCount()), prim.material});
      vertices.insert(vertices.end(), prim.vertices.begin(), prim.vertices.end());
      indices.insert(indices.end(), prim.indices.begin(), prim.indices.end());
    }
  }
  const VkBufferUsageFlags geometryUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                           VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
  m_vertices = vk::uploadBuffer(ctx, vertices.data(), vertices.size() * sizeof(shared::Vertex), geometryUsage,
                                "vertices");
  m_indices = vk::uploadBuffer(ctx, indices.data(), indices.size() * sizeof(uint32_t), geometryUsage, "indices");
  m_stats.geometryBytes = m_vertices.size() + m_indices.size();
  vertices = {};
  indices = {};

  // ---- Geometry records and BLAS inputs ------------------------------------------------------
  std::vector<GeometryRecord> records;
  std::vector<vk::BlasInput> blasInputs;
  std::vector<int> blasOfMesh(scene.meshes.size(), -1);
  m_firstGeometry.resize(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    m_firstGeometry[m] = uint32_t(records.size());
    vk::BlasInput input;
    input.name = fmt::format("BLAS {} '{}'", m, scene.meshes[m].name);
    for (const PrimRange& r : ranges[m]) {
      GeometryRecord rec{};
      rec.vertexAddress = m_vertices.address() + r.vertexOffset;
      rec.indexAddress = m_indices.address() + r.indexOffset;
      rec.materialIndex = r.material;
      rec.triangleCount = r.triangleCount;
      records.push_back(rec);
      m_stats.triangles += r.triangleCount;

      VkAccelerationStructureGeometryKHR g{VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR};
      g.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
      const bool masked = scene.materials[r.material].alphaMode == shared::kAlphaMask;
      g.flags = masked ? VK_GEOMETRY_NO_DUPLICATE_ANY_HIT_INVOCATION_BIT_KHR : VK_GEOMETRY_OPAQUE_BIT_KHR;
      auto& tri = g.geometry.triangles;
      tri.sType = VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR;
      tri.vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
      tri.vertexData.deviceAddress = rec.vertexAddress;
      tri.vertexStride = sizeof(shared::Vertex);
      tri.maxVertex = r.vertexCount > 0 ? r.vertexCount - 1 : 0;
      tri.indexType = VK_INDEX_TYPE_UINT32;
      tri.indexData.deviceAddress = rec.indexAddress;
      input.geometries.push_back(g);
      input.ranges.push_back({r.triangleCount, 0, 0, 0});
    }
    bool anyTriangles = false;
    for (const auto& rg : input.ranges) anyTriangles = anyTriangles || rg.primitiveCount > 0;
    if (anyTriangles) {
      blasOfMesh[m] = int(blasInputs.size());
      blasInputs.push_back(std::move(input));
    }
  }
  if (records.empty()) records.push_back(GeometryRecord{});
  m_geometries = vk::uploadBuffer(ctx, records.data(), records.size() * sizeof(GeometryRecord),
                                  VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "geometry records");

  vk::BlasBuildResult blas = [&] {
    const vk::MemoryScope accel(ctx, vk::MemoryCategory::AccelerationStructures);
    return vk::buildBlases(ctx, blasInputs, /*compact=*/true);
  }();
  m_stats.blasBuildMs = blas.buildMilliseconds;
  m_stats.blasCompactMs = blas.compactMilliseconds;
  m_stats.blasBytes = blas.sizeAfterCompaction;
  m_stats.blasBytesUncompacted = blas.sizeBeforeCompaction;
  m_blas.resize(scene.meshes.size());
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (blasOfMesh[m] >= 0) m_blas[m] = std::move(blas.blas[size_t(blasOfMesh[m])]);
  }

  // ---- Materials ------------------------------------------------------------------------------
  std::vector<shared::Material> materials = scene.materials;
  if (materials.empty()) materials.push_back(shared::Material{});
  for (auto& mat : materials) {
    auto clampTex = [&](int& t) { if (t >= int(scene.textures.size())) t = shared::kNoTexture; };
    clampTex(mat.baseColorTexture);
    clampTex(mat.metallicRoughnessTexture);
    clampTex(mat.normalTexture);
    clampTex(mat.emissiveTexture);
  }
  m_materials = vk::uploadBuffer(ctx, materials.data(), materials.size() * sizeof(shared::Material),
                                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, "materials");

  // ---- Textures and samplers ------------------------------------------------------------------
  for (const auto& s : scene.samplers) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = filter(s.magFilter);
    info.minFilter = filter(s.minFilter);
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = addressMode(s.wrapS);
    info.addressModeV = addressMode(s.wrapT);
    info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.maxLod = 0.0f;
    VkSampler sampler = VK_NULL_HANDLE;
    vk::check(vkCreateSampler(ctx.device(), &info, nullptr, &sampler), "vkCreateSampler");
    m_samplers.push_back(sampler);
  }
  if (m_samplers.empty()) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = VK_FILTER_LINEAR;
    info.minFilter = VK_FILTER_LINEAR;
    VkSampler sampler = VK_NULL_HANDLE;
    vk::check(vkCreateSampler(ctx.device(), &info, nullptr, &sampler), "vkCreateSampler");
    m_samplers.push_back(sampler);
  }
  std::vector<VkDescriptorImageInfo> imageInfos;
  if (!scene.textures.empty()) {
    VkDeviceSize total = 0;
    for (const auto& t : scene.textures) total += t.rgba8.size();
    vk::Buffer staging(ctx, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUsage::Upload, "texture staging");
    VkDeviceSize offset = 0;
    std::vector<VkDeviceSize> offsets;
    for (const auto& t : scene.textures) {
      if (t.rgba8.size() != size_t(t.width) * t.height * 4 || t.width == 0 || t.height == 0) {
        throw Error(fmt::format("{}: texture '{}' has inconsistent size", scene.source, t.name));
      }
      std::memcpy(static_cast<uint8_t*>(staging.mapped()) + offset, t.rgba8.data(), t.rgba8.size());
      offsets.push_back(offset);
      offset += t.rgba8.size();
      m_textures.emplace_back(ctx, t.width, t.height, t.srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
                              VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "texture " + t.name);
    }
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
      for (size_t i = 0; i < m_textures.size(); ++i) {
        vk::transitionImage(cmd, m_textures[i].handle(), VK_IMAGE_LAYOUT_UNDEFINED,
                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkBufferImageCopy region{};
        region.bufferOffset = offsets[i];
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {m_textures[i].width(), m_textures[i].height(), 1};
        vkCmdCopyBufferToImage(cmd, staging.handle(), m_textures[i].handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                               1, &region);
        vk::transitionImage(cmd, m_textures[i].handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
      }
    });
    for (size_t i = 0; i < m_textures.size(); ++i) {
      uint32_t s = scene.textures[i].sampler < m_samplers.size() ? scene.textures[i].sampler : 0;
      imageInfos.push_back({m_samplers[s], m_textures[i].view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
    }
  }

  // ---- Instances and TLAS ---------------------------------------------------------------------
  for (uint32_t i = 0; i < scene.instances.size(); ++i) {
    const auto& inst = scene.instances[i];
    if (inst.mesh >= scene.meshes.size()) {
      throw Error(fmt::format("{}: instance '{}' mesh {} out of range", scene.source, inst.name, inst.mesh));
    }
    if (!m_blas[inst.mesh]) continue;
    m_tlasInstances.push_back(i);
    m_hasMotion = m_hasMotion || inst.motion.type != scene::InstanceMotion::Type::None;
    for (const auto& prim : scene.meshes[inst.mesh].primitives) m_stats.instancedTriangles += prim.triangleCount();
  }
  m_instances = vk::Buffer(ctx, std::max<size_t>(m_tlasInstances.size(), 1) * sizeof(InstanceRecord),
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::Upload, "instance records");
  {
    const vk::MemoryScope accel(ctx, vk::MemoryCategory::AccelerationStructures);
    m_tlas = std::make_unique<vk::Tlas>(ctx, uint32_t(m_tlasInstances.size()));
  }
  {
    const vk::MemoryScope lights(ctx, vk::MemoryCategory::Lights);
    m_lights = std::make_unique<GpuLights>(ctx, scene, m_tlasInstances);
  }

  m_rayCounters = vk::Buffer(ctx, shared::kRayCounterSlots * sizeof(uint32_t),
                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryUsage::DeviceLocal, "ray counters");
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vkCmdFillBuffer(cmd, m_rayCounters.handle(), 0, VK_WHOLE_SIZE, 0);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR,
                      VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  });

  // ---- The scene set ----------------------------------------------------------------------------
  const VkShaderStageFlags rayStages = VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR |
                                       VK_SHADER_STAGE_ANY_HIT_BIT_KHR | VK_SHADER_STAGE_MISS_BIT_KHR |
                                       VK_SHADER_STAGE_COMPUTE_BIT;
  const uint32_t textureCount = uint32_t(std::max<size_t>(imageInfos.size(), 1));
  m_set = vk::DescriptorSet(
      ctx,
      {
          {shared::kSceneBindingTlas, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1, rayStages},
          {shared::kSceneBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingGeometries, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingMaterials, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingLightAlias, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingEmitters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingEnvironmentMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, rayStages},
          {shared::kSceneBindingEnvironmentAlias, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingEnvironmentInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingRayCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rayStages},
          {shared::kSceneBindingTextures, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16384, rayStages, true},
      },
      textureCount, "scene");
  m_set.writeAccel(shared::kSceneBindingTlas, m_tlas->accel().handle());
  m_set.writeBuffer(shared::kSceneBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_instances.handle());
  m_set.writeBuffer(shared::kSceneBindingGeometries, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_geometries.handle());
  m_set.writeBuffer(shared::kSceneBindingMaterials, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_materials.handle());
  m_set.writeBuffer(shared::kSceneBindingLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_lights->records().handle());
  m_set.writeBuffer(shared::kSceneBindingLightAlias, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_lights->alias().handle());
  m_set.writeBuffer(shared::kSceneBindingEmitters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_lights->emitters().handle());
  m_set.writeSampledImages(shared::kSceneBindingEnvironmentMap,
                           {{m_lights->environmentSampler(), m_lights->environmentImage().view(),
                             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}});
  m_set.writeBuffer(shared::kSceneBindingEnvironmentAlias, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    m_lights->environmentAlias().handle());
  m_set.writeBuffer(shared::kSceneBindingEnvironmentInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                    m_lights->environmentInfo().handle());
  m_set.writeBuffer(shared::kSceneBindingRayCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, m_rayCounters.handle());
  m_set.writeSampledImages(shared::kSceneBindingTextures, imageInfos);
}

GpuScene::~GpuScene() {
  vkDeviceWaitIdle(m_ctx.device());
  for (VkSampler s : m_samplers) vkDestroySampler(m_ctx.device(), s, nullptr);
}

void GpuScene::recordUpdate(VkCommandBuffer cmd, float frame) {
  auto* records = static_cast<InstanceRecord*>(m_instances.mapped());
  if (m_built && (!m_hasMotion || frame == m_lastFrame)) {
    // Nothing moved since the frame rendered last (a paused animation): no TLAS build, and the
    // instances were where they are now, so the motion they showed then is gone (cleared once).
    if (m_hasMotion && !m_motionCleared) {
      for (uint32_t t = 0; t < m_tlasInstances.size(); ++t) records[t].prevWorldFromWorld = glm::mat4(1.0f);
      m_motionCleared = true;
    }
    return;
  }
  // "Previous" is the frame rendered last (the viewer's animation may jump or pause); before the
  // first, one frame back.
  const float prevFrame = m_built ? m_lastFrame : frame - 1.0f;
  std::vector<VkAccelerationStructureInstanceKHR> instances;
  instances.reserve(m_tlasInstances.size());
  for (uint32_t t = 0; t < m_tlasInstances.size(); ++t) {
    const scene::Instance& inst = m_scene.instances[m_tlasInstances[t]];
    const glm::mat4 world = scene::instanceTransformAt(inst, frame);
    const glm::mat4 prev = scene::instanceTransformAt(inst, prevFrame);
    const float det = glm::determinant(glm::mat3(world));
    InstanceRecord rec{};
    rec.worldFromObject = world;
    rec.prevWorldFromWorld = glm::mat4(1.0f);
    if (prevFrame >= 0.0f && prev != world) rec.prevWorldFromWorld = glm::mat4(glm::dmat4(prev) * glm::inverse(glm::dmat4(world)));
    rec.firstGeometry = m_firstGeometry[inst.mesh];
    rec.meshIndex = inst.mesh;
    rec.determinantSign = det < 0.0f ? -1.0f : 1.0f;
    records[t] = rec;

    bool doubleSided = false;
    for (const auto& prim : m_scene.meshes[inst.mesh].primitives) {
      doubleSided = doubleSided || m_scene.materials[prim.material].doubleSided != 0u;
    }
    VkAccelerationStructureInstanceKHR vi{};
    vi.transform = toVk(world);
    vi.instanceCustomIndex = m_tlasInstances[t] & 0xFFFFFFu;
    vi.mask = 0xFF;
    vi.instanceShaderBindingTableRecordOffset = 0;
    // Vulkan's default facing (clockwise in a left-handed frame, like DXR) is glTF's
    // counter-clockwise in its right-handed frame, and it is decided in object space, so a
    // mirroring instance (negative determinant, where glTF makes clockwise the front in world
    // space) needs no flag either.
    vi.flags = (doubleSided ? VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR : 0);
    vi.accelerationStructureReference = m_blas[inst.mesh].address();
    instances.push_back(vi);
  }
  m_tlas->recordBuild(cmd, instances);
  m_built = true;
  m_motionCleared = false;
  m_lastFrame = frame;
}

}  // namespace restir::render
