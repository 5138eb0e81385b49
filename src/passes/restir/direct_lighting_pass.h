// ReSTIR direct lighting (Bitterli et al. 2020): initial RIS, temporal reuse, spatial reuse and
// shading, with the reservoirs they share. Stages that trace are raygen shaders; the reuse stages
// are compute shaders unless unbiased weights need visibility. Reads the scene's lights
// (render/gpu_lights.h) and writes the frame's lighting and direct images.
#pragma once

#include <memory>

#include "passes/restir/direct_lighting_settings.h"
#include "passes/restir/reservoir_slices.h"
#include "passes/restir/restir_io.h"
#include "render/pass.h"

namespace restir::passes {

class DirectLightingPass : public render::Pass {
 public:
  explicit DirectLightingPass(const render::PassResources& resources);
  ~DirectLightingPass() override;

  std::string_view name() const override { return "direct lighting"; }
  bool enabled(const render::RendererSettings& settings) const override;
  render::PassIo io() const override {
    using render::Resource;
    return {{Resource::Tlas, Resource::GBuffer, Resource::PrevGBuffer},
            {Resource::Lighting, Resource::DirectAov}};
  }
  // Records presampling, initial sampling, the enabled reuse stages and shading, each in a timer
  // scope ("presample", "initial", "temporal", "spatial", "shade"). Shade writes the lighting image.
  void record(render::FrameContext& frame) override;
  void resetHistory() override { m_historyValid = false; }

  const vk::Image& debugImage() const { return m_debug; }  // see kLightBindingDebug
  // Reservoir slices the buffer holds now (each 20 bytes x pixels; grown on the first frame that
  // needs more: planReservoirSlices).
  uint32_t reservoirSlices() const { return m_slices; }
  // The push constants these settings give on frame 0 (tests read the source distribution).
  shared::DirectLightingConstants constantsFor(const DirectLightingSettings& s, const render::DirectMis& mis) const {
    return constants(0, s, mis);
  }

 private:
  shared::DirectLightingConstants constants(uint32_t frameIndex, const DirectLightingSettings& s,
                                            const render::DirectMis& mis) const;
  void barrier(VkCommandBuffer cmd) const;
  // Makes the reservoir buffer hold `slices` slices (dropping the history when it grows).
  void ensureSlices(uint32_t slices);

  render::PassResources m_resources;
  vk::Buffer m_reservoirs;
  vk::Image m_debug;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::RayTracingPipeline> m_initial, m_shade, m_temporalVisibility, m_spatialVisibility;
  std::unique_ptr<vk::ComputePipeline> m_temporal, m_spatial, m_presample, m_boilingFilter;
  vk::Buffer m_tiles;
  uint32_t m_tileCapacity = 0;  // entries m_tiles holds
  bool m_historyValid = false;
  uint32_t m_historySlice = ReservoirSlicePlan::kNone;
  uint32_t m_slices = 0;
};

}  // namespace restir::passes
