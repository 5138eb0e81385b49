// The scene's lights on the GPU (bindings kSceneBindingLights / LightAlias / Emitters of the
// scene set): the light records and power alias table of scene::buildLightList, and the
// emitter lookup that maps a triangle a ray hit to its light index (for MIS of BRDF-sampled
// rays). Built once with the GpuScene, which owns it; every pass that samples or hits lights
// reads it there.
#pragma once

#include <vector>

#include "scene/light_list.h"
#include "scene/scene.h"
#include "vk/resources.h"

namespace restir::render {

// The emitter lookup of passes/indirect/indirect_io.h for this scene: TLAS instances in GpuScene
// order (`tlasInstances[t]` is the scene instance of TLAS instance t), lights as buildLightList
// made them. Throws restir::Error if the lights do not match the scene's emissive triangles.
std::vector<uint32_t> buildEmitterLookup(const scene::Scene& scene, const std::vector<uint32_t>& tlasInstances,
                                         const scene::LightList& lights);

class GpuLights {
 public:
  GpuLights(const vk::Context& ctx, const scene::Scene& scene, const std::vector<uint32_t>& tlasInstances);

  const scene::LightList& list() const { return m_list; }
  uint32_t count() const { return uint32_t(m_list.lights.size()); }
  // Whether lights can be chosen in proportion to power (some light has power > 0).
  bool hasPowerTable() const { return !m_list.powerTable.empty(); }
  const vk::Buffer& records() const { return m_records; }
  const vk::Buffer& alias() const { return m_alias; }
  const vk::Buffer& emitters() const { return m_emitters; }
  uint64_t bytes() const { return m_records.size() + m_alias.size() + m_emitters.size(); }

 private:
  scene::LightList m_list;
  vk::Buffer m_records;
  vk::Buffer m_alias;
  vk::Buffer m_emitters;
};

}  // namespace restir::render
