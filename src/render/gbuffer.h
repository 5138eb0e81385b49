// The G-buffer: the render-size targets of shared/bindings.h (packed integer storage images in
// the formats of shared/gbuffer_pack.h, and the rgba16f colour, all in GENERAL layout), the
// frame-constant buffer, and the descriptor sets kSetGBuffer / kSetPrevGBuffer every pass binds.
// The surface and material targets are double-buffered so that last frame's stay readable
// (temporal reuse, SVGF and accumulation reproject into them); the shading target (emission,
// material) and the colour target are single. Motion vectors are not stored: the sets also bind
// the scene's instance records (setInstances), from which gbuffer_access.glsl rebuilds them.
// Owned by the Renderer; the G-buffer pass (passes/gbuffer) writes it.
#pragma once

#include <array>

#include "shared/bindings.h"
#include "vk/pipeline.h"

namespace restir::render {

// The physical targets, in binding order (kGBufferBindingSurface + index).
enum class GBufferImage : uint32_t { Surface, Material, Shading, Color, Count };

// The logical targets Renderer::readbackTarget decodes, each as four float channels:
//   Position  xyz world position, w linear depth (0 = no surface)
//   Normal    xyz shading normal, w roughness
//   GeoNormal xyz geometric normal, w metalness
//   Albedo    rgb linear base colour, a coverage alpha
//   Motion    xy previous pixel position - current sample position (pixels), z hit instance (-1 none), w 0
//   Emission  rgb emitted radiance toward the camera, a material index + 1 (0 = no surface)
//   Color     the beauty image
enum class GBufferTarget : uint32_t { Position, Normal, GeoNormal, Albedo, Motion, Emission, Color, Count };

class GBuffer {
 public:
  GBuffer(const vk::Context& ctx, uint32_t width, uint32_t height);

  // Starts a frame: swaps current and previous surfaces and uploads `frame`, with
  // prevGBufferCamera / prevGBufferJitter set to what the previous surfaces were rendered with.
  // Targets are in GENERAL layout from the first call on (`cmd` records that transition once).
  void beginFrame(VkCommandBuffer cmd, const shared::FrameConstants& frame);
  // Binds the scene's InstanceRecord[] (GpuScene::instanceRecords) at kGBufferBindingInstances of
  // both sets. Once, before the first frame.
  void setInstances(const vk::Buffer& records);

  const vk::Image& image(GBufferImage t) const { return image(m_current, t); }
  const vk::Image& previousImage(GBufferImage t) const { return image(1 - m_current, t); }
  const vk::Image& colorTarget() const { return m_color; }
  // The camera and jitter this frame's targets were rendered with (what decoding positions needs).
  const shared::CameraData& camera() const { return m_camera[m_current]; }
  shared::vec2 jitter() const { return m_jitter[m_current]; }
  // The camera this frame's motion vectors point into (FrameConstants::prevCamera).
  const shared::CameraData& motionCamera() const { return m_motionCamera; }
  // The one layout of both sets (frame constants + targets); current and previous differ in the
  // surface and material targets and share the frame constants, shading and colour targets.
  VkDescriptorSetLayout setLayout() const { return m_sets[0].layout(); }
  VkDescriptorSet currentSet() const { return m_sets[m_current].set(); }
  VkDescriptorSet previousSet() const { return m_sets[1 - m_current].set(); }
  // False until two frames began (no previous surfaces yet).
  bool hasPrevious() const { return m_frames >= 2; }
  uint32_t width() const { return m_width; }
  uint32_t height() const { return m_height; }
  // Bytes per pixel of all targets, both frames: 2 x (16 + 8) + 8 + 8.
  static constexpr uint32_t kBytesPerPixel = 2 * (16 + 8) + 8 + 8;

 private:
  static constexpr size_t kDoubleTargets = 2;  // surface, material
  const vk::Image& image(uint32_t set, GBufferImage t) const {
    if (t == GBufferImage::Color) return m_color;
    if (t == GBufferImage::Shading) return m_shading;
    return m_surfaces[set][size_t(t)];
  }

  uint32_t m_width, m_height;
  std::array<std::array<vk::Image, kDoubleTargets>, 2> m_surfaces;
  vk::Image m_shading;
  vk::Image m_color;
  vk::Buffer m_frameConstants;
  std::array<vk::DescriptorSet, 2> m_sets;
  std::array<shared::CameraData, 2> m_camera{};
  std::array<shared::vec2, 2> m_jitter{};
  shared::CameraData m_motionCamera{};
  uint32_t m_current = 1;
  uint32_t m_frames = 0;
};

}  // namespace restir::render
