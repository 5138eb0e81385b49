// The viewer's present pass: encodes a linear rgba16f image for display (present.comp: exposure,
// ACES fit or clamp, sRGB) into an rgba8 image and blits that to a swapchain image.
// The source is the Renderer's output image, or an image the CPU filled (AOVs the Renderer
// maps on the CPU, see viewer.cpp).
#pragma once

#include <cstdint>
#include <memory>

#include "app/viewer/present_io.h"
#include "core/image.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace restir::app {

class Presenter {
 public:
  explicit Presenter(const vk::Context& ctx);

  // Sizes the rgba8 image and the CPU image to the render size; waits for the GPU.
  void resize(uint32_t width, uint32_t height);
  // Copies `image` (the render size) to the staging buffer; the next record() with a null
  // source uploads and shows it.
  void stageCpuImage(const ImageF& image);

  // Records: (upload,) encode `source` (GENERAL layout; null = the staged CPU image), blit to
  // `target` (TRANSFER_DST_OPTIMAL layout, any size). The caller waits for the previous frame.
  void record(VkCommandBuffer cmd, const vk::Image* source, const shared::PresentConstants& constants,
              VkImage target, VkExtent2D targetExtent);

  // The display-encoded image of the last record() (rgba8, GENERAL between frames).
  const vk::Image& encoded() const { return m_encoded; }

 private:
  const vk::Context& m_ctx;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::ComputePipeline> m_pipeline;
  vk::Image m_encoded;     // rgba8 storage: what the window shows under the panel
  vk::Image m_cpuImage;    // rgba16f storage: CPU-mapped AOVs (clamped to the largest finite half)
  vk::Buffer m_cpuStaging;  // host-visible copy source for m_cpuImage
  VkImageView m_boundSource = VK_NULL_HANDLE;
};

}  // namespace restir::app
