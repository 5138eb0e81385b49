// ReSTIR GI (Ouyang et al. 2021): resampled indirect lighting. Initial sampling traces one path
// per pixel (the first bounce x_s and the radiance the path tracer brings back from it), then
// temporal and spatial reuse of those samples through GI reservoirs with the reconnection shift,
// and shading. It replaces the indirect pass while --indirect restir-gi: it writes the indirect
// AOV, adds into the lighting image, and closes the BRDF half of the direct lighting exactly as
// the indirect pass does (FrameContext::directMis). Stages are raygen shaders; shaders/shared/
// restir_gi.h holds the maths.
#pragma once

#include <memory>

#include "passes/restir_gi/restir_gi_io.h"
#include "passes/restir_gi/restir_gi_settings.h"
#include "render/pass.h"

namespace restir::passes {

class RestirGiPass : public render::Pass {
 public:
  explicit RestirGiPass(const render::PassResources& resources);
  ~RestirGiPass() override;

  std::string_view name() const override { return "restir gi"; }
  bool enabled(const render::RendererSettings& settings) const override;
  render::PassIo io() const override {
    using render::Resource;
    return {{Resource::Tlas, Resource::GBuffer, Resource::PrevGBuffer, Resource::Lighting, Resource::DirectAov},
            {Resource::Lighting, Resource::IndirectAov, Resource::DirectAov}};
  }
  // Records initial sampling, the enabled reuse stages and shading, each in a timer scope
  // ("gi-initial", "gi-temporal", "gi-spatial", "gi-shade"). The reservoirs, debug image and
  // pipelines are made on the first frame that uses the pass.
  void record(render::FrameContext& frame) override;
  void skipped() override { m_historyValid = false; }
  void resetHistory() override { m_historyValid = false; }

  bool allocated() const { return m_initial != nullptr; }
  // x final M, y final W, z reconnection length |x_s - x_r| (world units), w luminance of the
  // final sample's L_o(x_s); valid once allocated().
  const vk::Image& debugImage() const { return m_debug; }
  // The push constants of the reuse and shading stages for these settings.
  shared::RestirGiConstants constants(const render::RendererSettings& settings, uint32_t frameIndex) const;

 private:
  void allocate(VkCommandBuffer cmd);

  render::PassResources m_resources;
  float m_sceneDiagonal = 1.0f;
  vk::Buffer m_reservoirs;
  vk::Image m_debug;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::RayTracingPipeline> m_initial, m_temporal, m_spatial, m_shade;
  std::unique_ptr<vk::ComputePipeline> m_finalize;       // gi_finalize.comp, the second half of gi-initial
  std::unique_ptr<vk::ComputePipeline> m_boilingFilter;  // gi_boiling_filter.comp, in gi-temporal's scope
  bool m_historyValid = false;
  uint32_t m_parity = 0;
};

}  // namespace restir::passes
