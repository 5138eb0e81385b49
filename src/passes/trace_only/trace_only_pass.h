// The bare-trace pass (`--trace-only primary|shadow|random`): the kind of ray a tracing pass
// traces, over the same scene and G-buffer, without its shading (trace_only.rgen), so that
// `restir bench --trace-limits` can put each pass's rays per second against the hardware's.
// When on, the real-time frame is tlas, gbuffer, trace-only.
#pragma once

#include <memory>

#include "passes/trace_only/trace_only_io.h"
#include "passes/trace_only/trace_only_settings.h"
#include "render/pass.h"

namespace restir::passes {

class TraceOnlyPass : public render::Pass {
 public:
  explicit TraceOnlyPass(const render::PassResources& resources);
  ~TraceOnlyPass() override;

  std::string_view name() const override { return "trace-only"; }
  bool enabled(const render::RendererSettings& settings) const override;
  render::PassIo io() const override { return {{render::Resource::Tlas, render::Resource::GBuffer}, {}}; }
  // One ray per pixel of the selected kind (timer scope "trace-primary", "trace-shadow" or
  // "trace-random"); the pipeline and output image are made on first use.
  void record(render::FrameContext& frame) override;

  // x: 0 where no ray was traced, 1 where it hit, 2 where it missed (the rays traced are the
  // pixels with x > 0). Empty until the first record.
  const vk::Image& output() const { return m_output; }

 private:
  render::PassResources m_resources;
  vk::Image m_output;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::RayTracingPipeline> m_pipeline;
};

}  // namespace restir::passes
