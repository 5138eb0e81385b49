// The last pass of a frame: emission + lighting into the colour target, with accumulation.
// It owns the lighting image that the lighting passes write (direct) and add to (indirect),
// and that a denoiser filters in place of.
#pragma once

#include <memory>

#include "passes/composite/composite_io.h"
#include "passes/gbuffer/gbuffer_pass.h"

namespace restir::passes {

class CompositePass {
 public:
  CompositePass(const vk::Context& ctx, const GBufferPass& gbuffer);

  // `lighting` is the image to composite: lightingImage() or a denoiser's output (rgba32f,
  // GENERAL layout). `c` says how to accumulate (composite_io.h); a frame that accumulates
  // writes the other of the two accumulation images than the one it reads as history.
  void record(VkCommandBuffer cmd, const vk::Image& lighting, const shared::CompositeConstants& c);

  // Reflected radiance of the frame without the primary-hit emission: the lighting passes
  // write and add into it.
  const vk::Image& lightingImage() const { return m_lighting; }
  // The accumulation the last accumulating frame wrote: rgb mean, a frames of history.
  const vk::Image& accumulationImage() const { return m_accum[m_parity ^ 1u]; }

 private:
  VkDescriptorSet setFor(const vk::Image& lighting);

  const vk::Context& m_ctx;
  const GBufferPass& m_gbuffer;
  vk::Image m_lighting;
  vk::Image m_accum[2];      // accumulation ping-pong: frame writes m_accum[m_parity]
  vk::DescriptorSet m_sets[2];
  uint32_t m_parity = 0;
  VkImageView m_boundLighting[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  std::unique_ptr<vk::ComputePipeline> m_pipeline;
};

}  // namespace restir::passes
