// Indirect lighting: one path per pixel from the G-buffer's primary surface, continued by BRDF
// sampling (Fresnel-weighted choice of cosine or GGX visible-normal sampling) with RIS next-event
// estimation and MIS at every vertex (paths of 2 .. bounces reflections). It adds into the
// frame's lighting image after the direct-lighting pass wrote it, and keeps its own copy (AOV
// "indirect"). A raygen shader; see shaders/glsl/path_tracing.glsl.
#pragma once

#include <memory>

#include "passes/indirect/indirect_io.h"
#include "passes/indirect/indirect_settings.h"
#include "render/pass.h"

namespace restir::passes {

class IndirectPass : public render::Pass {
 public:
  explicit IndirectPass(const render::PassResources& resources);
  ~IndirectPass() override;

  std::string_view name() const override { return "indirect"; }
  bool enabled(const render::RendererSettings& settings) const override;
  render::PassIo io() const override {
    using render::Resource;
    return {{Resource::Tlas, Resource::GBuffer, Resource::Lighting, Resource::DirectAov},
            {Resource::Lighting, Resource::IndirectAov, Resource::DirectAov}};
  }
  // Traces the paths (timer scope "indirect") and adds them into the lighting image. Without
  // paths to trace (IndirectSettings::active() false) it only clears the indirect image, once.
  // With FrameContext::directMis on, the first bounce also adds the BRDF half of the direct
  // lighting to the lighting and direct images.
  void record(render::FrameContext& frame) override;
  // While ReSTIR GI runs instead, the indirect image is its: clear it again when this pass returns.
  void skipped() override { m_cleared = false; }

 private:
  render::PassResources m_resources;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::RayTracingPipeline> m_pipeline;
  bool m_cleared = false;
};

}  // namespace restir::passes
