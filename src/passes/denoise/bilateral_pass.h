// Joint bilateral denoiser (bilateral.comp): filters the frame's lighting image, guided by the
// G-buffer's world positions and normals, into its own output image, which composite then reads.
#pragma once

#include <memory>

#include "passes/denoise/denoise_io.h"
#include "passes/denoise/denoise_settings.h"
#include "render/pass.h"

namespace restir::passes {

class BilateralPass : public render::Pass {
 public:
  explicit BilateralPass(const render::PassResources& resources);
  ~BilateralPass() override;

  std::string_view name() const override { return "bilateral"; }
  bool enabled(const render::RendererSettings& settings) const override;
  render::PassIo io() const override {
    return {{render::Resource::GBuffer, render::Resource::Lighting}, {render::Resource::Denoised}};
  }
  // Filters lighting into output() (timer scope "denoise"; the image and pipeline are made on
  // first use) and points FrameContext::composited at it.
  void record(render::FrameContext& frame) override;

  // rgba32f, GENERAL layout: the filtered lighting (no emission); empty until the first record.
  const vk::Image& output() const { return m_output; }

 private:
  render::PassResources m_resources;
  vk::Image m_output;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::ComputePipeline> m_pipeline;
};

// Barrier between a denoiser stage's writes and the next compute (or transfer) reads.
void denoiseBarrier(VkCommandBuffer cmd);

}  // namespace restir::passes
