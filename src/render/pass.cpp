// Shared frame images and the set lists of the pass interface (pass.h).
#include "render/pass.h"

namespace restir::render {

const char* resourceName(Resource r) {
  switch (r) {
    case Resource::Tlas: return "tlas";
    case Resource::GBuffer: return "gbuffer";
    case Resource::PrevGBuffer: return "previous gbuffer";
    case Resource::Lighting: return "lighting";
    case Resource::DirectAov: return "direct";
    case Resource::IndirectAov: return "indirect";
    case Resource::Denoised: return "denoised";
    case Resource::Color: return "color";
  }
  return "?";
}

FrameImages::FrameImages(const vk::Context& ctx, uint32_t width, uint32_t height, const AovImages& aovs) {
  const vk::MemoryScope memory(ctx, vk::MemoryCategory::FrameImages);
  const VkImageUsageFlags usage =
      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  const VkFormat format = VK_FORMAT_R16G16B16A16_SFLOAT;
  m_lighting = vk::Image(ctx, width, height, format, usage, "lighting");
  m_direct = vk::Image(ctx, aovs.direct ? width : 1, aovs.direct ? height : 1, format, usage, "direct");
  m_indirect = vk::Image(ctx, aovs.indirect ? width : 1, aovs.indirect ? height : 1, format, usage, "indirect");
  // GENERAL and black from the start: a frame that skips a pass (--direct preview, --indirect
  // off) leaves its image as it is, and the AOVs read it.
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    const VkClearColorValue black{};
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    for (const vk::Image* i : {&m_lighting, &m_direct, &m_indirect}) {
      vk::transitionImage(cmd, i->handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
      vkCmdClearColorImage(cmd, i->handle(), VK_IMAGE_LAYOUT_GENERAL, &black, 1, &range);
    }
  });
}

uint64_t FrameImages::bytes() const {
  uint64_t texels = 0;
  for (const vk::Image* i : {&m_lighting, &m_direct, &m_indirect}) texels += uint64_t(i->width()) * i->height();
  return texels * 8;
}

std::vector<VkDescriptorSetLayout> PassResources::setLayouts(VkDescriptorSetLayout pass) const {
  std::vector<VkDescriptorSetLayout> layouts = {scene.layout(), gbuffer.setLayout(), gbuffer.setLayout()};
  if (pass != VK_NULL_HANDLE) layouts.push_back(pass);
  return layouts;
}

std::vector<VkDescriptorSet> PassResources::sets(VkDescriptorSet pass) const {
  std::vector<VkDescriptorSet> sets = {scene.set(), gbuffer.currentSet(), gbuffer.previousSet()};
  if (pass != VK_NULL_HANDLE) sets.push_back(pass);
  return sets;
}

}  // namespace restir::render
