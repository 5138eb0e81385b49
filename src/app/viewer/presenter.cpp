// The viewer's present pass (see presenter.h).
#include "app/viewer/presenter.h"

#include <cstring>

#include <glm/glm.hpp>
#include <glm/gtc/packing.hpp>

#include "core/error.h"
#include "shared/math_constants.h"

namespace restir::app {
namespace {

const uint32_t kPresentSpirv[] =
#include "present_comp.inc"
    ;

}  // namespace

Presenter::Presenter(const vk::Context& ctx) : m_ctx(ctx) {
  m_set = vk::DescriptorSet(
      ctx,
      {{shared::kPresentBindingSource, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT},
       {shared::kPresentBindingTarget, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT}},
      /* variableCount = */ 0, "present");
  m_pipeline = std::make_unique<vk::ComputePipeline>(ctx, vk::spirv(kPresentSpirv), std::vector{m_set.layout()},
                                                     uint32_t(sizeof(shared::PresentConstants)), "present");
}

void Presenter::resize(uint32_t width, uint32_t height) {
  m_encoded = vk::Image(m_ctx, width, height, VK_FORMAT_R8G8B8A8_UNORM,
                        VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "present encoded");
  m_cpuImage = vk::Image(m_ctx, width, height, VK_FORMAT_R16G16B16A16_SFLOAT,
                         VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "present cpu image");
  m_cpuStaging = vk::Buffer(m_ctx, VkDeviceSize(width) * height * 8, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                            vk::MemoryUsage::Upload, "present cpu staging");
  m_ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vk::transitionImage(cmd, m_encoded.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    vk::transitionImage(cmd, m_cpuImage.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
  });
  m_set.writeStorageImage(shared::kPresentBindingTarget, m_encoded.view());
  m_boundSource = VK_NULL_HANDLE;
}

void Presenter::stageCpuImage(const ImageF& image) {
  if (image.width != m_cpuImage.width() || image.height != m_cpuImage.height()) {
    throw Error("view: internal error: CPU image size differs from the render size");
  }
  // rgba16f like the renderer's output; values beyond the largest finite half show as it.
  auto* staging = static_cast<uint32_t*>(m_cpuStaging.mapped());
  for (size_t i = 0; i + 1 < image.rgba.size(); i += 2) {
    const glm::vec2 v = glm::clamp(glm::vec2(image.rgba[i], image.rgba[i + 1]), glm::vec2(-shared::kHalfMax), glm::vec2(shared::kHalfMax));
    staging[i / 2] = glm::packHalf2x16(v);
  }
}

void Presenter::record(VkCommandBuffer cmd, const vk::Image* source, const shared::PresentConstants& constants,
                       VkImage target, VkExtent2D targetExtent) {
  if (!source) {
    vk::transitionImage(cmd, m_cpuImage.handle(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {m_cpuImage.width(), m_cpuImage.height(), 1};
    vkCmdCopyBufferToImage(cmd, m_cpuStaging.handle(), m_cpuImage.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &region);
    vk::transitionImage(cmd, m_cpuImage.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
    source = &m_cpuImage;
  }
  if (source->view() != m_boundSource) {
    m_set.writeStorageImage(shared::kPresentBindingSource, source->view());
    m_boundSource = source->view();
  }
  // The renderer's (or the upload's) writes, before the encode reads.
  vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_WRITE_BIT,
                    VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  const uint32_t w = m_encoded.width(), h = m_encoded.height();
  m_pipeline->dispatch(cmd, {m_set.set()}, &constants, uint32_t(sizeof(constants)),
                       (w + shared::kPresentGroupSize - 1) / shared::kPresentGroupSize,
                       (h + shared::kPresentGroupSize - 1) / shared::kPresentGroupSize);

  vk::transitionImage(cmd, m_encoded.handle(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  VkImageBlit blit{};
  blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  blit.srcOffsets[1] = {int32_t(w), int32_t(h), 1};
  blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  blit.dstOffsets[1] = {int32_t(targetExtent.width), int32_t(targetExtent.height), 1};
  vkCmdBlitImage(cmd, m_encoded.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_NEAREST);
  vk::transitionImage(cmd, m_encoded.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
}

}  // namespace restir::app
