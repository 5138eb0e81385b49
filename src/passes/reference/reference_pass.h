// The reference mode (`restir render --mode reference`): an unbiased progressive path tracer with
// its own raygen (per-sample jitter, next-event estimation of one light chosen by power combined
// with BRDF sampling by the power heuristic, no reuse, no clamping), sharing the BRDF and lobe
// sampling of shaders/shared/bsdf_sampling.h with the indirect pass. It accumulates a running
// sum and writes the mean to the G-buffer colour target.
#pragma once

#include <memory>

#include "passes/reference/reference_io.h"
#include "render/pass.h"

namespace restir::passes {

class ReferencePass : public render::Pass {
 public:
  explicit ReferencePass(const render::PassResources& resources);
  ~ReferencePass() override;

  std::string_view name() const override { return "reference"; }
  bool enabled(const render::RendererSettings&) const override { return true; }
  render::PassIo io() const override {
    return {{render::Resource::Tlas, render::Resource::GBuffer}, {render::Resource::Color}};
  }
  // Adds FrameContext::referenceSamples paths per pixel (one dispatch, timer scope "reference")
  // with the bounces of the indirect settings (clamp and candidates ignored) and the --seed
  // streams; the pipeline and sum image are made on first use.
  void record(render::FrameContext& frame) override;
  void resetHistory() override { m_samples = 0; }
  uint32_t samples() const { return m_samples; }

 private:
  render::PassResources m_resources;
  vk::Image m_sum;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::RayTracingPipeline> m_pipeline;
  uint32_t m_samples = 0;
};

}  // namespace restir::passes
