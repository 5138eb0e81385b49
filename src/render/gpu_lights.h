// The scene's lights on the GPU (bindings kSceneBindingLights / LightAlias / Emitters /
// Environment* of the scene set): the light records and power alias table of
// scene::buildLightList, their compact records (shared/light_packing.h, what ReSTIR DI's target
// reads; bound in that pass's own set), the emitter lookup that maps a triangle a ray hit to its light index
// (for MIS of BRDF-sampled rays), and the environment map (texels, per-texel alias table,
// EnvironmentMapInfo; docs/environment.md). Built once with the GpuScene, which owns it; every
// pass that samples or hits lights reads it there.
#pragma once

#include <memory>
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
  ~GpuLights();
  GpuLights(const GpuLights&) = delete;
  GpuLights& operator=(const GpuLights&) = delete;

  // Rewrites what the environment's rotation and intensity (or its constant radiance) decide,
  // after they changed in `scene`, the scene this was built from: EnvironmentMapInfo, the
  // environment's light record (full and compact), the power alias table and, for a constant environment, its 1x1
  // map. The texels and the texel table depend on neither (docs/environment.md). Returns false,
  // changing nothing, when the light list would change in length (the environment's light
  // appears or vanishes: intensity to or from 0, or a map replaced): that needs a new GpuLights.
  // Waits for its copies; call between frames.
  bool updateEnvironment(const scene::Scene& scene);

  const scene::LightList& list() const { return m_list; }
  uint32_t count() const { return uint32_t(m_list.lights.size()); }
  // Whether lights can be chosen in proportion to power (some light has power > 0).
  bool hasPowerTable() const { return !m_list.powerTable.empty(); }
  const vk::Buffer& records() const { return m_records; }
  // CompactLight[count()] (at least one): compactLightFromRecord of each record, same order.
  const vk::Buffer& compactRecords() const { return m_compact; }
  const vk::Buffer& alias() const { return m_alias; }
  const vk::Buffer& emitters() const { return m_emitters; }
  // The environment: Scene::environmentMap, else Scene::environment as a 1x1 map (black: none).
  // The image is RGBA32F (docs/environment.md: half floats clip the sun) sampled through
  // environmentSampler() (linear, u repeats, v clamps to the edge).
  const vk::Image& environmentImage() const { return m_environmentImage; }
  VkSampler environmentSampler() const { return m_environmentSampler; }
  const vk::Buffer& environmentAlias() const { return m_environmentAlias; }
  const vk::Buffer& environmentInfo() const { return m_environmentInfo; }
  uint64_t bytes() const {
    return m_records.size() + m_compact.size() + m_alias.size() + m_emitters.size() + m_environmentAlias.size() +
           m_environmentInfo.size() + uint64_t(m_environmentImage.width()) * m_environmentImage.height() * 16u;
  }

 private:
  scene::LightList m_list;
  vk::Buffer m_records;
  vk::Buffer m_compact;
  vk::Buffer m_alias;
  vk::Buffer m_emitters;
  const vk::Context& m_ctx;
  // The scene's map when built (held, so a replaced map is never mistaken for it); null: the
  // constant form, a 1x1 map.
  std::shared_ptr<const scene::EnvironmentMap> m_map;
  vk::Image m_environmentImage;
  VkSampler m_environmentSampler = VK_NULL_HANDLE;
  vk::Buffer m_environmentAlias;
  vk::Buffer m_environmentInfo;
};

}  // namespace restir::render
