// The G-buffer: the render-size targets of shared/bindings.h (rgba32f storage images in GENERAL
// layout), the frame-constant buffer, and the descriptor sets kSetGBuffer / kSetPrevGBuffer every
// pass binds. The surface targets are double-buffered so that last frame's stay readable
// (temporal reuse, SVGF and accumulation reproject into them); the colour target is single.
// Owned by the Renderer; the G-buffer pass (passes/gbuffer) writes it.
#pragma once

#include <array>

#include "shared/bindings.h"
#include "vk/pipeline.h"

namespace restir::render {

// The targets, in binding order (kGBufferBindingPosition + index).
enum class GBufferTarget : uint32_t { Position, Normal, GeoNormal, Albedo, Motion, Emission, Color, Count };

class GBuffer {
 public:
  GBuffer(const vk::Context& ctx, uint32_t width, uint32_t height);

  // Starts a frame: swaps current and previous surfaces and uploads `frame`. Targets are in
  // GENERAL layout from the first call on (`cmd` records that transition once).
  void beginFrame(VkCommandBuffer cmd, const shared::FrameConstants& frame);

  const vk::Image& target(GBufferTarget t) const { return image(m_current, t); }
  const vk::Image& previousTarget(GBufferTarget t) const { return image(1 - m_current, t); }
  // The one layout of both sets (frame constants + targets); current and previous differ in the
  // surface targets and share the frame constants and the colour target.
  VkDescriptorSetLayout setLayout() const { return m_sets[0].layout(); }
  VkDescriptorSet currentSet() const { return m_sets[m_current].set(); }
  VkDescriptorSet previousSet() const { return m_sets[1 - m_current].set(); }
  // False until two frames began (no previous surfaces yet).
  bool hasPrevious() const { return m_frames >= 2; }
  uint32_t width() const { return m_width; }
  uint32_t height() const { return m_height; }
  uint64_t bytes() const;  // device memory of the targets

 private:
  static constexpr size_t kSurfaceTargets = size_t(GBufferTarget::Color);
  const vk::Image& image(uint32_t set, GBufferTarget t) const {
    return t == GBufferTarget::Color ? m_color : m_surfaces[set][size_t(t)];
  }

  uint32_t m_width, m_height;
  std::array<std::array<vk::Image, kSurfaceTargets>, 2> m_surfaces;
  vk::Image m_color;
  vk::Buffer m_frameConstants;
  std::array<vk::DescriptorSet, 2> m_sets;
  uint32_t m_current = 1;
  uint32_t m_frames = 0;
};

}  // namespace restir::render
