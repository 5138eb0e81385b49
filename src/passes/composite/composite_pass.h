// The last pass of a frame: emission + lighting into the colour target, with accumulation (a
// running mean of a still view, or reprojected exponential accumulation while the camera or an
// instance moves).
#pragma once

#include <memory>

#include "passes/composite/composite_io.h"
#include "render/pass.h"

namespace restir::passes {

class CompositePass : public render::Pass {
 public:
  explicit CompositePass(const render::PassResources& resources);
  ~CompositePass() override;

  std::string_view name() const override { return "composite"; }
  bool enabled(const render::RendererSettings& settings) const override;
  render::PassIo io() const override {
    using render::Resource;
    return {{Resource::GBuffer, Resource::PrevGBuffer, Resource::Lighting, Resource::Denoised}, {Resource::Color}};
  }
  // Composites FrameContext::composited (the lighting, or a denoiser's output) into the colour
  // target (timer scope "composite"), accumulating as RendererSettings::accumulate says; a frame
  // that accumulates writes the other of the two accumulation images than the one it reads.
  void record(render::FrameContext& frame) override;
  void skipped() override;
  // Drops the accumulation (new settings, a camera cut the front end knows of).
  void resetHistory() override;

  // The accumulation the last accumulating frame wrote: rgb mean, a frames of history (1 x 1
  // placeholders until a frame accumulates: most runs never do).
  const vk::Image& accumulationImage() const { return m_accum[m_parity ^ 1u]; }
  uint32_t accumulatedFrames() const { return m_accumulated; }

 private:
  VkDescriptorSet setFor(const vk::Image& lighting);
  // Makes the accumulation images `width` x `height` (rgba32f: a running mean of many frames
  // keeps fp32) and points the sets at them.
  void allocateAccumulation(uint32_t width, uint32_t height);

  render::PassResources m_resources;
  vk::Image m_accum[2];  // accumulation ping-pong: a frame writes m_accum[m_parity]
  vk::DescriptorSet m_sets[2];
  uint32_t m_parity = 0;
  VkImageView m_boundLighting[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  std::unique_ptr<vk::ComputePipeline> m_pipeline;
  uint32_t m_accumulated = 0;  // frames in the running mean of a still view
  bool m_history = false;      // the last frame wrote the accumulation image (either mode)
};

}  // namespace restir::passes
