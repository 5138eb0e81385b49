// The G-buffer pass: a ray-tracing pipeline (raygen, closest hit, miss, alpha-mask any hit)
// tracing one primary ray per pixel into the targets of render/gbuffer.h (layout:
// shared/bindings.h), with motion vectors and a headlight preview shading into the colour target.
#pragma once

#include <memory>

#include "passes/gbuffer/gbuffer_io.h"
#include "render/pass.h"

namespace restir::passes {

class GBufferPass : public render::Pass {
 public:
  explicit GBufferPass(const render::PassResources& resources);
  ~GBufferPass() override;

  std::string_view name() const override { return "gbuffer"; }
  bool enabled(const render::RendererSettings&) const override { return true; }
  render::PassIo io() const override {
    return {{render::Resource::Tlas}, {render::Resource::GBuffer, render::Resource::Color}};
  }
  // Traces the frame's primary rays (timer scope "gbuffer"); the Renderer began the G-buffer's
  // frame (GBuffer::beginFrame) before.
  void record(render::FrameContext& frame) override;

 private:
  render::PassResources m_resources;
  std::unique_ptr<vk::RayTracingPipeline> m_pipeline;
};

}  // namespace restir::passes
