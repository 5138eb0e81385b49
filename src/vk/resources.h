// RAII buffers and images, one memory allocation each (restir allocates few, large resources).
#pragma once

#include <cstdint>
#include <string>

#include <vulkan/vulkan.h>

#include "vk/context.h"

namespace restir::vk {

enum class MemoryUsage {
  DeviceLocal,  // GPU only; filled by copies
  Upload,       // host-visible, coherent, mapped (staging, per-frame constants)
  Readback,     // host-visible, cached if possible, mapped
};

class Buffer {
 public:
  Buffer() = default;
  // Adds SHADER_DEVICE_ADDRESS to `usage` whenever it is a storage/AS buffer.
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory,
         const std::string& name);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return m_buffer; }
  VkDeviceSize size() const { return m_size; }
  VkDeviceAddress address() const { return m_address; }
  void* mapped() const { return m_mapped; }  // non-null for Upload/Readback
  explicit operator bool() const { return m_buffer != VK_NULL_HANDLE; }

 private:
  void release();
  const Context* m_ctx = nullptr;
  MemoryCategory m_category = MemoryCategory::Other;  // where m_bytes are counted (Context::memory)
  VkDeviceSize m_bytes = 0;                           // the allocation's size
  VkBuffer m_buffer = VK_NULL_HANDLE;
  VkDeviceMemory m_memory = VK_NULL_HANDLE;
  VkDeviceSize m_size = 0;
  VkDeviceAddress m_address = 0;
  void* m_mapped = nullptr;
};

// A device-local buffer filled from host memory through a staging buffer (waits for the copy).
Buffer uploadBuffer(const Context& ctx, const void* data, VkDeviceSize size, VkBufferUsageFlags usage,
                    const std::string& name);

class Image {
 public:
  Image() = default;
  Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
        const std::string& name);
  ~Image();
  Image(Image&& other) noexcept;
  Image& operator=(Image&& other) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  VkImage handle() const { return m_image; }
  VkImageView view() const { return m_view; }
  VkFormat format() const { return m_format; }
  uint32_t width() const { return m_width; }
  uint32_t height() const { return m_height; }

 private:
  void release();
  const Context* m_ctx = nullptr;
  MemoryCategory m_category = MemoryCategory::Other;  // where m_bytes are counted (Context::memory)
  VkDeviceSize m_bytes = 0;                           // the allocation's size
  VkImage m_image = VK_NULL_HANDLE;
  VkImageView m_view = VK_NULL_HANDLE;
  VkDeviceMemory m_memory = VK_NULL_HANDLE;
  VkFormat m_format = VK_FORMAT_UNDEFINED;
  uint32_t m_width = 0, m_height = 0;
};

// Sets the category new allocations of `ctx` are counted under for its lifetime (vk/memory.h).
class MemoryScope {
 public:
  MemoryScope(const Context& ctx, MemoryCategory category) : m_ctx(ctx), m_outer(ctx.memory().scope) {
    ctx.memory().scope = category;
  }
  ~MemoryScope() { m_ctx.memory().scope = m_outer; }
  MemoryScope(const MemoryScope&) = delete;
  MemoryScope& operator=(const MemoryScope&) = delete;

 private:
  const Context& m_ctx;
  MemoryCategory m_outer;
};

// A whole-image layout transition with a full memory dependency (simple and correct; restir's
// passes are few and large).
void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to);

// A global memory barrier between two pipeline stages.
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                   VkPipelineStageFlags dstStage, VkAccessFlags dstAccess);

// Rounds `value` up to a multiple of `alignment` (a power of two).
inline VkDeviceSize alignUp(VkDeviceSize value, VkDeviceSize alignment) {
  return (value + alignment - 1) & ~(alignment - 1);
}

}  // namespace restir::vk
