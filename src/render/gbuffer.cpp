// G-buffer targets and their descriptor sets (gbuffer.h).
#include "render/gbuffer.h"

#include <cstring>
#include <string>

namespace restir::render {
namespace {

const char* kTargetNames[] = {"gbuffer surface", "gbuffer material"};

}  // namespace

GBuffer::GBuffer(const vk::Context& ctx, uint32_t width, uint32_t height) : m_width(width), m_height(height) {
  const vk::MemoryScope memory(ctx, vk::MemoryCategory::GBuffer);
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                  VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  const VkFormat formats[kDoubleTargets] = {VK_FORMAT_R32G32B32A32_UINT, VK_FORMAT_R32G32_UINT};
  for (size_t s = 0; s < 2; ++s) {
    for (size_t i = 0; i < kDoubleTargets; ++i) {
      m_surfaces[s][i] = vk::Image(ctx, width, height, formats[i], usage, std::string(kTargetNames[i]) + (s ? " B" : " A"));
    }
  }
  m_shading = vk::Image(ctx, width, height, VK_FORMAT_R32G32_UINT, usage, "gbuffer shading");
  m_color = vk::Image(ctx, width, height, VK_FORMAT_R16G16B16A16_SFLOAT, usage | VK_IMAGE_USAGE_SAMPLED_BIT, "color");
  m_frameConstants = vk::Buffer(ctx, sizeof(shared::FrameConstants), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                vk::MemoryUsage::Upload, "frame constants");
  const VkShaderStageFlags stages = VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_COMPUTE_BIT;
  std::vector<vk::DescriptorSet::Binding> bindings = {
      {shared::kGBufferBindingFrame, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, stages}};
  for (uint32_t i = 0; i < shared::kGBufferTargetCount; ++i) {
    bindings.push_back({shared::kGBufferBindingSurface + i, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, stages});
  }
  bindings.push_back({shared::kGBufferBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, stages});
  for (uint32_t s = 0; s < 2; ++s) {
    m_sets[s] = vk::DescriptorSet(ctx, bindings, 0, s ? "gbuffer B" : "gbuffer A");
    m_sets[s].writeBuffer(shared::kGBufferBindingFrame, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, m_frameConstants.handle());
    for (uint32_t i = 0; i < shared::kGBufferTargetCount; ++i) {
      m_sets[s].writeStorageImage(shared::kGBufferBindingSurface + i, image(s, GBufferImage(i)).view());
    }
  }
}

void GBuffer::setInstances(const vk::Buffer& records) {
  for (auto& set : m_sets) set.writeBuffer(shared::kGBufferBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, records.handle());
}

void GBuffer::beginFrame(VkCommandBuffer cmd, const shared::FrameConstants& frame) {
  if (m_frames == 0) {
    for (auto& set : m_surfaces) {
      for (auto& t : set) vk::transitionImage(cmd, t.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    }
    vk::transitionImage(cmd, m_shading.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
    vk::transitionImage(cmd, m_color.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL);
  }
  m_current = 1 - m_current;
  ++m_frames;
  m_camera[m_current] = frame.camera;
  m_jitter[m_current] = frame.jitter;
  m_motionCamera = frame.prevCamera;
  shared::FrameConstants constants = frame;
  // Before a second frame there are no previous surfaces: they are never read (hasPrevious), but
  // the fields then name this frame's camera.
  const uint32_t previous = m_frames >= 2 ? 1 - m_current : m_current;
  constants.prevGBufferCamera = m_camera[previous];
  constants.prevGBufferJitter = m_jitter[previous];
  std::memcpy(m_frameConstants.mapped(), &constants, sizeof(constants));
}

}  // namespace restir::render
