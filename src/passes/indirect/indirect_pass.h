// Indirect lighting: one path per pixel from the G-buffer's primary surface, continued by BRDF
// sampling (Fresnel-weighted choice of cosine or GGX visible-normal sampling) with RIS next-event
// estimation and MIS at every vertex (paths of 2 .. bounces reflections). It adds into the
// composite's lighting image after the direct-lighting pass wrote it, and keeps its own copy
// (AOV "indirect"). A raygen shader; see shaders/glsl/path_tracing.glsl.
#pragma once

#include <memory>
#include <vector>

#include "passes/gbuffer/gbuffer_pass.h"
#include "passes/indirect/indirect_io.h"
#include "passes/restir/direct_lighting_pass.h"
#include "shared/brdf.h"  // kLobe* for record()

namespace restir::passes {

struct IndirectSettings {
  bool enabled = true;
  uint32_t bounces = 3;     // longest path in reflections, direct lighting included (1 = no indirect)
  uint32_t candidates = 4;  // RIS candidates of each next-event estimate
  uint32_t rrStart = 2;     // Russian roulette when continuing from the vertex of this reflection on
  float clamp = 0.0f;       // firefly clamp of each contribution's largest channel; 0 = off (unbiased)

  bool active() const { return enabled && bounces > 1; }
};

// The emitter lookup of indirect_io.h for this scene: TLAS instances in GpuScene order
// (`tlasInstances[t]` is the scene instance of TLAS instance t), lights as buildLightList made
// them. Throws restir::Error if the lights do not match the scene's emissive triangles.
std::vector<uint32_t> buildEmitterLookup(const scene::Scene& scene, const std::vector<uint32_t>& tlasInstances,
                                         const scene::LightList& lights);

// The descriptor set and pipeline pieces the indirect and reference passes share.
class PathTracingResources {
 public:
  PathTracingResources(const vk::Context& ctx, const render::GpuScene& scene, const DirectLightingPass& direct);
  // Set 2 with the light, alias and emitter buffers written; the caller writes the images.
  vk::DescriptorSet makeSet(const std::string& name) const;
  std::unique_ptr<vk::RayTracingPipeline> makePipeline(vk::SpirvCode raygen, VkDescriptorSetLayout gbufferLayout,
                                                       VkDescriptorSetLayout set2Layout, const char* name) const;
  // Constants every path pass needs: lights, source distribution (power when available), lobes.
  shared::PathTracingConstants baseConstants(uint32_t lobes) const;

 private:
  const vk::Context& m_ctx;
  const render::GpuScene& m_scene;
  const DirectLightingPass& m_direct;
  vk::Buffer m_emitters;
};

class IndirectPass {
 public:
  // `lighting`: the composite's lighting image (the direct stage has written it when record runs).
  IndirectPass(const vk::Context& ctx, const render::GpuScene& scene, const GBufferPass& gbuffer,
               const DirectLightingPass& direct, const vk::Image& lighting);
  ~IndirectPass();

  // Traces the paths and adds them into the lighting image; with !settings.active() only clears
  // the indirect image (once). `lobes`: kLobe* (the direct pass's --lambert applies here too).
  // `directMisSource`: the direct pass's candidate source (kSource*) when it weights its light
  // samples for MIS (DirectLightingSettings::bsdfMis); the first bounce then adds the BRDF half
  // of the direct lighting. kInvalidLight: it does not.
  void record(VkCommandBuffer cmd, uint32_t frameIndex, const IndirectSettings& settings, uint32_t lobes,
              uint32_t seed = 0, uint32_t directMisSource = shared::kInvalidLight, float directMisBoost = 1.0f);

  const vk::Image& indirectImage() const { return m_indirect; }

 private:
  const GBufferPass& m_gbuffer;
  const render::GpuScene& m_scene;
  PathTracingResources m_resources;
  vk::Image m_indirect;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::RayTracingPipeline> m_pipeline;
  bool m_cleared = false;
};

}  // namespace restir::passes
