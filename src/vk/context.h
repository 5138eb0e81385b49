// The Vulkan instance, the chosen ray-tracing device, one queue, and the extension entry
// points restir uses. Optional Khronos validation with an error counter.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/memory.h"

namespace restir::vk {

struct ContextOptions {
  bool validation = false;   // enable VK_LAYER_KHRONOS_validation and count its errors
  std::string device;        // "" = best device; else an index ("1") or a name substring
  std::vector<const char*> instanceExtensions;  // extra (e.g. surface extensions for the viewer)
  std::vector<const char*> deviceExtensions;    // extra (e.g. VK_KHR_swapchain)
  bool printValidationMessages = true;          // print each validation error/warning to stderr
  // With `validation`: also the layer's synchronization validation (VK_EXT_validation_features),
  // which reports missing or insufficient barriers as SYNC-HAZARD-* errors. The environment
  // variable RESTIR_SYNC_VALIDATION=1 turns it on for every validated context (the suite's
  // sync-validation run of the GPU tests uses that).
  bool syncValidation = false;
};

// What `restir devices` prints: one row per physical device.
struct DeviceInfo {
  uint32_t index = 0;
  std::string name;
  std::string type;      // "discrete GPU", "integrated GPU", "virtual GPU", "CPU", "other"
  std::string driver;    // driver name and info
  std::string apiVersion;
  bool usable = false;   // has everything restir needs
  std::string missing;   // comma-separated list of what it lacks, empty when usable
};

std::vector<DeviceInfo> listDevices();

// Extension functions (VK_KHR_acceleration_structure, VK_KHR_ray_tracing_pipeline,
// VK_EXT_debug_utils), loaded with vkGetDeviceProcAddr / vkGetInstanceProcAddr.
struct ExtensionFunctions {
  PFN_vkCreateAccelerationStructureKHR createAccelerationStructure = nullptr;
  PFN_vkDestroyAccelerationStructureKHR destroyAccelerationStructure = nullptr;
  PFN_vkGetAccelerationStructureBuildSizesKHR getAccelerationStructureBuildSizes = nullptr;
  PFN_vkGetAccelerationStructureDeviceAddressKHR getAccelerationStructureDeviceAddress = nullptr;
  PFN_vkCmdBuildAccelerationStructuresKHR cmdBuildAccelerationStructures = nullptr;
  PFN_vkCmdCopyAccelerationStructureKHR cmdCopyAccelerationStructure = nullptr;
  PFN_vkCmdWriteAccelerationStructuresPropertiesKHR cmdWriteAccelerationStructuresProperties = nullptr;
  PFN_vkCreateRayTracingPipelinesKHR createRayTracingPipelines = nullptr;
  PFN_vkGetRayTracingShaderGroupHandlesKHR getRayTracingShaderGroupHandles = nullptr;
  PFN_vkCmdTraceRaysKHR cmdTraceRays = nullptr;
  PFN_vkSetDebugUtilsObjectNameEXT setDebugUtilsObjectName = nullptr;
};

class Context {
 public:
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return m_instance; }
  VkPhysicalDevice physicalDevice() const { return m_physicalDevice; }
  VkDevice device() const { return m_device; }
  VkQueue queue() const { return m_queue; }
  uint32_t queueFamily() const { return m_queueFamily; }
  const ExtensionFunctions& ext() const { return m_ext; }
  const DeviceInfo& deviceInfo() const { return m_info; }

  const VkPhysicalDeviceProperties& properties() const { return m_properties; }
  const VkPhysicalDeviceRayTracingPipelinePropertiesKHR& rayTracingProperties() const { return m_rtProperties; }
  const VkPhysicalDeviceAccelerationStructurePropertiesKHR& accelProperties() const { return m_asProperties; }
  float timestampPeriodNs() const { return m_properties.limits.timestampPeriod; }
  const VkPhysicalDeviceMemoryProperties& memoryProperties() const { return m_memoryProperties; }
  // The largest single allocation the driver promises to serve (Vulkan 1.1 maintenance3), bytes.
  VkDeviceSize maxMemoryAllocationSize() const { return m_maxMemoryAllocationSize; }

  // Memory type with all `required` property flags among `typeBits`; ~0u if none.
  uint32_t findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const;

  // Records with `record`, submits, and waits for the queue (uploads, builds, readbacks).
  void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

  // Validation errors seen so far (0 when validation is off).
  uint32_t validationErrorCount() const { return m_validationErrors.load(); }
  uint32_t validationWarningCount() const { return m_validationWarnings.load(); }
  // Messages whose id starts with SYNC-HAZARD (counted among the errors too).
  uint32_t syncHazardCount() const { return m_syncHazards.load(); }
  bool validationEnabled() const { return m_validation; }
  bool syncValidationEnabled() const { return m_syncValidation; }

  void setName(uint64_t handle, VkObjectType type, const std::string& name) const;

  // What every Buffer and Image of this context holds, by category (vk/memory.h).
  MemoryTracker& memory() const { return m_memory; }

 private:
  void destroy();
  static VKAPI_ATTR VkBool32 VKAPI_CALL debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT types,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                      void* user);

  VkInstance m_instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
  VkPhysicalDevice m_physicalDevice = VK_NULL_HANDLE;
  VkDevice m_device = VK_NULL_HANDLE;
  VkQueue m_queue = VK_NULL_HANDLE;
  uint32_t m_queueFamily = 0;
  VkCommandPool m_commandPool = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties m_properties{};
  VkPhysicalDeviceMemoryProperties m_memoryProperties{};
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR m_rtProperties{};
  VkPhysicalDeviceAccelerationStructurePropertiesKHR m_asProperties{};
  VkDeviceSize m_maxMemoryAllocationSize = ~VkDeviceSize(0);
  ExtensionFunctions m_ext;
  DeviceInfo m_info;
  mutable MemoryTracker m_memory;
  bool m_validation = false;
  bool m_printValidation = true;
  std::atomic<uint32_t> m_validationErrors{0};
  std::atomic<uint32_t> m_validationWarnings{0};
  std::atomic<uint32_t> m_syncHazards{0};
  bool m_syncValidation = false;
};

}  // namespace restir::vk
