// Buffers, images, staging uploads and barriers.
#include "vk/resources.h"

#include <algorithm>
#include <cstring>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "vk/check.h"

namespace restir::vk {
namespace {

std::string mebibytes(VkDeviceSize bytes) { return fmt::format("{:.1f} MiB", double(bytes) / (1024.0 * 1024.0)); }

VkDeviceMemory allocate(const Context& ctx, const VkMemoryRequirements& req, MemoryUsage usage,
                        bool deviceAddress, const std::string& name) {
  VkMemoryPropertyFlags want = 0;
  VkMemoryPropertyFlags fallback = 0;
  switch (usage) {
    case MemoryUsage::DeviceLocal:
      want = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      fallback = 0;
      break;
    case MemoryUsage::Upload:
      want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      fallback = want;
      break;
    case MemoryUsage::Readback:
      want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT |
             VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      fallback = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      break;
  }
  uint32_t type = ctx.findMemoryType(req.memoryTypeBits, want);
  if (type == ~0u) type = ctx.findMemoryType(req.memoryTypeBits, fallback);
  if (type == ~0u) throw Error(fmt::format("{}: no suitable GPU memory type", name));
  // Requests that cannot fit are refused here, with the resource's name, before the driver sees
  // them (an allocation larger than its heap is invalid usage, not just a failure).
  const VkPhysicalDeviceMemoryProperties& properties = ctx.memoryProperties();
  const VkDeviceSize heapSize = properties.memoryHeaps[properties.memoryTypes[type].heapIndex].size;
  if (req.size > heapSize)
    throw Error(fmt::format("{}: {} does not fit in GPU memory (the whole heap is {})", name, mebibytes(req.size),
                            mebibytes(heapSize)));
  if (req.size > ctx.maxMemoryAllocationSize())
    throw Error(fmt::format("{}: {} does not fit in one GPU allocation (the device's limit is {})", name,
                            mebibytes(req.size), mebibytes(ctx.maxMemoryAllocationSize())));
  VkMemoryAllocateFlagsInfo flags{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO};
  flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.pNext = deviceAddress ? &flags : nullptr;
  info.allocationSize = req.size;
  info.memoryTypeIndex = type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkResult r = vkAllocateMemory(ctx.device(), &info, nullptr, &memory);
  if (r != VK_SUCCESS) fail(r, fmt::format("allocating {} for {}", mebibytes(req.size), name));
  return memory;
}

}  // namespace

Buffer::Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUsage memory,
               const std::string& name)
    : m_ctx(&ctx), m_size(size) {
  const VkBufferUsageFlags addressable = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT |
                                         VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR |
                                         VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR |
                                         VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR;
  const bool deviceAddress = (usage & addressable) != 0;
  if (deviceAddress) usage |= VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
  // Larger than every heap: refused with its name before the driver is asked.
  const VkPhysicalDeviceMemoryProperties& properties = ctx.memoryProperties();
  VkDeviceSize largestHeap = 0;
  for (uint32_t i = 0; i < properties.memoryHeapCount; ++i)
    largestHeap = std::max(largestHeap, properties.memoryHeaps[i].size);
  if (size > largestHeap)
    throw Error(fmt::format("{}: {} does not fit in GPU memory (the largest heap is {})", name, mebibytes(size),
                            mebibytes(largestHeap)));
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size > 0 ? size : 16;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  if (const VkResult r = vkCreateBuffer(ctx.device(), &info, nullptr, &m_buffer); r != VK_SUCCESS)
    fail(r, fmt::format("creating {} ({})", name, mebibytes(info.size)));
  try {
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device(), m_buffer, &req);
    m_memory = allocate(ctx, req, memory, deviceAddress, name);
    m_category = ctx.memory().scope;
    m_bytes = req.size;
    ctx.memory().add(m_category, m_bytes);
    check(vkBindBufferMemory(ctx.device(), m_buffer, m_memory, 0), "vkBindBufferMemory");
    if (memory != MemoryUsage::DeviceLocal) {
      check(vkMapMemory(ctx.device(), m_memory, 0, VK_WHOLE_SIZE, 0, &m_mapped), "vkMapMemory");
    }
    if (deviceAddress) {
      VkBufferDeviceAddressInfo addr{VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO};
      addr.buffer = m_buffer;
      m_address = vkGetBufferDeviceAddress(ctx.device(), &addr);
    }
    ctx.setName(uint64_t(m_buffer), VK_OBJECT_TYPE_BUFFER, name);
  } catch (...) {
    release();
    throw;
  }
}

Buffer::~Buffer() { release(); }

Buffer::Buffer(Buffer&& other) noexcept { *this = std::move(other); }

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this != &other) {
    release();
    m_ctx = std::exchange(other.m_ctx, nullptr);
    m_category = other.m_category;
    m_bytes = std::exchange(other.m_bytes, 0);
    m_buffer = std::exchange(other.m_buffer, VK_NULL_HANDLE);
    m_memory = std::exchange(other.m_memory, VK_NULL_HANDLE);
    m_size = std::exchange(other.m_size, 0);
    m_address = std::exchange(other.m_address, 0);
    m_mapped = std::exchange(other.m_mapped, nullptr);
  }
  return *this;
}

void Buffer::release() {
  if (!m_ctx) return;
  if (m_bytes) m_ctx->memory().remove(m_category, m_bytes);
  m_bytes = 0;
  if (m_buffer) vkDestroyBuffer(m_ctx->device(), m_buffer, nullptr);
  if (m_memory) vkFreeMemory(m_ctx->device(), m_memory, nullptr);
  m_buffer = VK_NULL_HANDLE;
  m_memory = VK_NULL_HANDLE;
  m_mapped = nullptr;
  m_ctx = nullptr;
}

Buffer uploadBuffer(const Context& ctx, const void* data, VkDeviceSize size, VkBufferUsageFlags usage,
                    const std::string& name) {
  Buffer buffer(ctx, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::DeviceLocal, name);
  if (size == 0) return buffer;
  const MemoryScope transient(ctx, MemoryCategory::Other);
  Buffer staging(ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload, name + " (staging)");
  std::memcpy(staging.mapped(), data, size);
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, 0, size};
    vkCmdCopyBuffer(cmd, staging.handle(), buffer.handle(), 1, &region);
  });
  return buffer;
}

Image::Image(const Context& ctx, uint32_t width, uint32_t height, VkFormat format, VkImageUsageFlags usage,
             const std::string& name)
    : m_ctx(&ctx), m_format(format), m_width(width), m_height(height) {
  const uint32_t maxSide = ctx.properties().limits.maxImageDimension2D;
  if (width == 0 || height == 0 || width > maxSide || height > maxSide)
    throw Error(fmt::format("{}: {} x {} pixels does not fit the device's images (1 to {} pixels a side)", name, width,
                            height, maxSide));
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  if (const VkResult r = vkCreateImage(ctx.device(), &info, nullptr, &m_image); r != VK_SUCCESS)
    fail(r, fmt::format("creating {} ({} x {})", name, width, height));
  try {
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device(), m_image, &req);
    m_memory = allocate(ctx, req, MemoryUsage::DeviceLocal, false, name);
    m_category = ctx.memory().scope;
    m_bytes = req.size;
    ctx.memory().add(m_category, m_bytes);
    check(vkBindImageMemory(ctx.device(), m_image, m_memory, 0), "vkBindImageMemory");
    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = m_image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    check(vkCreateImageView(ctx.device(), &view, nullptr, &m_view), "vkCreateImageView");
    ctx.setName(uint64_t(m_image), VK_OBJECT_TYPE_IMAGE, name);
  } catch (...) {
    release();
    throw;
  }
}

Image::~Image() { release(); }

Image::Image(Image&& other) noexcept { *this = std::move(other); }

Image& Image::operator=(Image&& other) noexcept {
  if (this != &other) {
    release();
    m_ctx = std::exchange(other.m_ctx, nullptr);
    m_category = other.m_category;
    m_bytes = std::exchange(other.m_bytes, 0);
    m_image = std::exchange(other.m_image, VK_NULL_HANDLE);
    m_view = std::exchange(other.m_view, VK_NULL_HANDLE);
    m_memory = std::exchange(other.m_memory, VK_NULL_HANDLE);
    m_format = other.m_format;
    m_width = other.m_width;
    m_height = other.m_height;
  }
  return *this;
}

void Image::release() {
  if (!m_ctx) return;
  if (m_bytes) m_ctx->memory().remove(m_category, m_bytes);
  m_bytes = 0;
  if (m_view) vkDestroyImageView(m_ctx->device(), m_view, nullptr);
  if (m_image) vkDestroyImage(m_ctx->device(), m_image, nullptr);
  if (m_memory) vkFreeMemory(m_ctx->device(), m_memory, nullptr);
  m_view = VK_NULL_HANDLE;
  m_image = VK_NULL_HANDLE;
  m_memory = VK_NULL_HANDLE;
  m_ctx = nullptr;
}

void transitionImage(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to) {
  VkImageMemoryBarrier barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  barrier.oldLayout = from;
  barrier.newLayout = to;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image;
  barrier.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 0,
                       nullptr, 0, nullptr, 1, &barrier);
}

void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags srcAccess,
                   VkPipelineStageFlags dstStage, VkAccessFlags dstAccess) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = srcAccess;
  barrier.dstAccessMask = dstAccess;
  vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

const char* memoryCategoryName(MemoryCategory c) {
  switch (c) {
    case MemoryCategory::SceneGeometry: return "scene_geometry";
    case MemoryCategory::AccelerationStructures: return "acceleration_structures";
    case MemoryCategory::Lights: return "lights";
    case MemoryCategory::GBuffer: return "gbuffer";
    case MemoryCategory::FrameImages: return "frame_images";
    case MemoryCategory::Reservoirs: return "reservoirs";
    case MemoryCategory::Denoiser: return "denoiser";
    case MemoryCategory::Other: return "other";
    case MemoryCategory::Count: break;
  }
  return "?";
}

}  // namespace restir::vk
