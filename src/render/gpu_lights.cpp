// Light records, power alias table and emitter lookup on the GPU (gpu_lights.h).
#include "render/gpu_lights.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/error.h"
#include "passes/indirect/indirect_io.h"

namespace restir::render {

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
    : m_list(scene::buildLightList(scene)) {
  // Buffers need at least one element even when the scene has no lights.
  std::vector<shared::LightRecord> lights = m_list.lights;
  if (lights.empty()) lights.push_back(shared::LightRecord{});
  std::vector<shared::AliasEntry> alias = m_list.powerTable;
  if (alias.empty()) alias.push_back(shared::AliasEntry{});
  m_records = vk::uploadBuffer(ctx, lights.data(), lights.size() * sizeof(lights[0]), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                               "lights");
  m_alias = vk::uploadBuffer(ctx, alias.data(), alias.size() * sizeof(alias[0]), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                             "light alias table");
  const std::vector<uint32_t> lookup = buildEmitterLookup(scene, tlasInstances, m_list);
  m_emitters = vk::uploadBuffer(ctx, lookup.data(), lookup.size() * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                "emitter lookup");
}

}  // namespace restir::render
