// The scene on the GPU: one vertex and one index buffer for all primitives, materials, bindless
// textures, one compacted BLAS per mesh, a TLAS over the instances, the lights and environment
// map (gpu_lights.h), and the descriptor set kSetScene (shared/bindings.h) that holds them all.
#pragma once

#include <memory>
#include <vector>

#include "render/gpu_lights.h"
#include "scene/scene.h"
#include "vk/accel.h"
#include "vk/pipeline.h"

namespace restir::render {

struct GpuSceneStats {
  uint64_t triangles = 0;         // over BLASes (each mesh once)
  uint64_t instancedTriangles = 0;
  double blasBuildMs = 0.0;       // GPU time, all BLAS builds
  double blasCompactMs = 0.0;     // GPU time, compaction copies
  uint64_t blasBytes = 0;         // after compaction
  uint64_t blasBytesUncompacted = 0;
  uint64_t geometryBytes = 0;     // vertex + index buffers
};

class GpuScene {
 public:
  GpuScene(const vk::Context& ctx, const scene::Scene& scene);
  ~GpuScene();
  GpuScene(const GpuScene&) = delete;
  GpuScene& operator=(const GpuScene&) = delete;

  // Sets the instance transforms of `frame` (and those of the frame of the last call as the
  // previous ones: prevWorldFromWorld; `frame - 1` on the first call) and records a TLAS build
  // when anything moved or nothing was built yet. Call before the passes trace.
  void recordUpdate(VkCommandBuffer cmd, float frame);

  VkDescriptorSetLayout layout() const { return m_set.layout(); }
  VkDescriptorSet set() const { return m_set.set(); }
  const GpuSceneStats& stats() const { return m_stats; }
  bool hasMotion() const { return m_hasMotion; }
  // InstanceRecord[] of the last recordUpdate, one per TLAS instance (host-visible and mapped:
  // instanceRecord reads one on the CPU).
  const vk::Buffer& instanceRecords() const { return m_instances; }
  const shared::InstanceRecord& instanceRecord(uint32_t tlasInstance) const {
    return static_cast<const shared::InstanceRecord*>(m_instances.mapped())[tlasInstance];
  }
  // The scene instance of each TLAS instance (gl_InstanceID indexes this).
  const std::vector<uint32_t>& tlasInstances() const { return m_tlasInstances; }
  const scene::Scene& scene() const { return m_scene; }
  const GpuLights& lights() const { return *m_lights; }
  // kRayCounterSlots uints (shared/ray_counters.h), bound at kSceneBindingRayCounters, zero at
  // creation; the Renderer counts rays into them on request and reads them back.
  const vk::Buffer& rayCounters() const { return m_rayCounters; }
  // The scene's environment rotation or intensity changed: GpuLights::updateEnvironment(scene()).
  bool updateEnvironment() { return m_lights->updateEnvironment(m_scene); }

 private:
  const vk::Context& m_ctx;
  const scene::Scene& m_scene;
  vk::Buffer m_vertices;
  vk::Buffer m_indices;
  vk::Buffer m_materials;
  vk::Buffer m_geometries;
  vk::Buffer m_instances;  // host-visible InstanceRecord[], rewritten by recordUpdate
  std::vector<vk::Image> m_textures;
  std::vector<VkSampler> m_samplers;
  std::vector<vk::AccelStruct> m_blas;     // per mesh (empty handle for meshes without triangles)
  std::vector<uint32_t> m_firstGeometry;   // per mesh
  std::vector<uint32_t> m_tlasInstances;   // scene instance index of each TLAS instance
  std::unique_ptr<vk::Tlas> m_tlas;
  std::unique_ptr<GpuLights> m_lights;
  vk::Buffer m_rayCounters;
  vk::DescriptorSet m_set;
  GpuSceneStats m_stats;
  bool m_hasMotion = false;
  bool m_built = false;
  bool m_motionCleared = false;  // prevWorldFromWorld set to the identity since the last build (paused)
  float m_lastFrame = -1.0f;
};

}  // namespace restir::render
