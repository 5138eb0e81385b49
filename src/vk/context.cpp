// Instance and device creation, device choice (discrete GPU with ray-tracing pipelines first,
// lavapipe last), the validation-error counter, and extension entry points.
#include "vk/context.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"
#include "vk/check.h"

namespace restir::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

const std::vector<const char*> kRequiredDeviceExtensions = {
    VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME,
    VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME,
    VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME,
};

std::string deviceTypeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

// Lower is better.
int deviceTypeRank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

bool hasLayer(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

// The feature chain restir enables; also used to query what a device supports.
struct FeatureChain {
  VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkPhysicalDeviceVulkan12Features v12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceAccelerationStructureFeaturesKHR as{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR};
  VkPhysicalDeviceRayTracingPipelineFeaturesKHR rt{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR};
  FeatureChain() {
    features2.pNext = &v12;
    v12.pNext = &as;
    as.pNext = &rt;
  }
  FeatureChain(const FeatureChain&) = delete;
};

struct Capability {
  std::vector<std::string> missing;
  uint32_t queueFamily = ~0u;
};

Capability examine(VkPhysicalDevice pd) {
  Capability cap;
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(pd, &props);
  if (props.apiVersion < VK_API_VERSION_1_2) cap.missing.push_back("Vulkan 1.2");

  uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> exts(count);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, exts.data());
  for (const char* want : kRequiredDeviceExtensions) {
    bool found = std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
      return std::strcmp(e.extensionName, want) == 0;
    });
    if (!found) cap.missing.push_back(want);
  }
  if (cap.missing.empty()) {
    FeatureChain f;
    vkGetPhysicalDeviceFeatures2(pd, &f.features2);
    auto need = [&](VkBool32 v, const char* name) { if (!v) cap.missing.push_back(name); };
    need(f.rt.rayTracingPipeline, "rayTracingPipeline");
    need(f.as.accelerationStructure, "accelerationStructure");
    need(f.v12.bufferDeviceAddress, "bufferDeviceAddress");
    need(f.v12.descriptorIndexing, "descriptorIndexing");
    need(f.v12.runtimeDescriptorArray, "runtimeDescriptorArray");
    need(f.v12.descriptorBindingPartiallyBound, "descriptorBindingPartiallyBound");
    need(f.v12.descriptorBindingVariableDescriptorCount, "descriptorBindingVariableDescriptorCount");
    need(f.v12.shaderSampledImageArrayNonUniformIndexing, "shaderSampledImageArrayNonUniformIndexing");
    need(f.v12.scalarBlockLayout, "scalarBlockLayout");
    need(f.v12.timelineSemaphore, "timelineSemaphore");
    need(f.v12.hostQueryReset, "hostQueryReset");
    need(f.features2.features.shaderInt64, "shaderInt64");
  }

  uint32_t familyCount = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &familyCount, families.data());
  for (uint32_t i = 0; i < familyCount; ++i) {
    const VkQueueFlags want = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & want) == want && families[i].timestampValidBits > 0) {
      cap.queueFamily = i;
      break;
    }
  }
  if (cap.queueFamily == ~0u) cap.missing.push_back("a graphics+compute queue with timestamps");
  return cap;
}

DeviceInfo describe(VkPhysicalDevice pd, uint32_t index) {
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  props2.pNext = &driver;
  vkGetPhysicalDeviceProperties2(pd, &props2);
  const VkPhysicalDeviceProperties& p = props2.properties;
  DeviceInfo info;
  info.index = index;
  info.name = p.deviceName;
  info.type = deviceTypeName(p.deviceType);
  info.driver = fmt::format("{} {}", driver.driverName, driver.driverInfo);
  info.apiVersion = fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(p.apiVersion),
                                VK_API_VERSION_MINOR(p.apiVersion), VK_API_VERSION_PATCH(p.apiVersion));
  Capability cap = examine(pd);
  info.usable = cap.missing.empty();
  for (size_t i = 0; i < cap.missing.size(); ++i) info.missing += (i ? ", " : "") + cap.missing[i];
  return info;
}

VkInstance createInstance(bool validation, bool syncValidation, const std::vector<const char*>& extra,
                          bool& debugUtils) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "restir";
  app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
  app.pEngineName = "restir";
  app.apiVersion = VK_API_VERSION_1_2;

  std::vector<const char*> extensions = extra;
  std::vector<const char*> layers;
  debugUtils = false;
  if (validation) {
    if (!hasLayer(kValidationLayer)) {
      throw Error("--validate: the Khronos validation layer (VK_LAYER_KHRONOS_validation) is not "
                  "installed (Debian package vulkan-validationlayers)");
    }
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    debugUtils = true;
  }
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  // Synchronization validation: the layer's VK_EXT_validation_features (layers up to 1.3.2xx;
  // newer ones accept it too, alongside VK_EXT_layer_settings).
  const VkValidationFeatureEnableEXT syncEnable = VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  if (validation && syncValidation) {
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = &syncEnable;
    info.pNext = &features;
    extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  }
  info.pApplicationInfo = &app;
  info.enabledLayerCount = uint32_t(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER) {
    throw Error("no Vulkan driver found (install mesa-vulkan-drivers, or a GPU driver)");
  }
  check(r, "vkCreateInstance");
  return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  vkEnumeratePhysicalDevices(instance, &count, devices.data());
  return devices;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::vector<DeviceInfo> listDevices() {
  bool debugUtils = false;
  VkInstance instance = createInstance(false, false, {}, debugUtils);
  std::vector<DeviceInfo> infos;
  auto devices = physicalDevices(instance);
  for (uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
  vkDestroyInstance(instance, nullptr);
  return infos;
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debugCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                      VkDebugUtilsMessageTypeFlagsEXT,
                                                      const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                      void* user) {
  auto* self = static_cast<Context*>(user);
  const char* kind = "info";
  if (data->pMessageIdName && std::strncmp(data->pMessageIdName, "SYNC-HAZARD", 11) == 0)
    self->m_syncHazards.fetch_add(1);
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    self->m_validationErrors.fetch_add(1);
    kind = "error";
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    self->m_validationWarnings.fetch_add(1);
    kind = "warning";
  }
  if (self->m_printValidation) {
    std::fprintf(stderr, "restir: validation %s: %s\n", kind, data->pMessage ? data->pMessage : "");
  }
  return VK_FALSE;
}

// RESTIR_SYNC_VALIDATION=1 (or any value but 0 and empty).
static bool syncValidationFromEnvironment() {
  const char* value = std::getenv("RESTIR_SYNC_VALIDATION");
  return value && *value && std::strcmp(value, "0") != 0;
}

Context::Context(const ContextOptions& options)
    : m_validation(options.validation),
      m_printValidation(options.printValidationMessages),
      m_syncValidation(options.validation && (options.syncValidation || syncValidationFromEnvironment())) {
  bool debugUtils = false;
  m_instance = createInstance(options.validation, m_syncValidation, options.instanceExtensions, debugUtils);
  try {
    if (debugUtils) {
      auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(m_instance, "vkCreateDebugUtilsMessengerEXT"));
      VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
      info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                             VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
      info.pfnUserCallback = &Context::debugCallback;
      info.pUserData = this;
      check(create(m_instance, &info, nullptr, &m_messenger), "vkCreateDebugUtilsMessengerEXT");
      m_ext.setDebugUtilsObjectName = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
          vkGetInstanceProcAddr(m_instance, "vkSetDebugUtilsObjectNameEXT"));
    }

    // Choose the device.
    auto devices = physicalDevices(m_instance);
    if (devices.empty()) throw Error("no Vulkan device found");
    int chosen = -1;
    if (!options.device.empty()) {
      bool isIndex = std::all_of(options.device.begin(), options.device.end(),
                                 [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
      for (uint32_t i = 0; i < devices.size() && chosen < 0; ++i) {
        DeviceInfo info = describe(devices[i], i);
        bool match = isIndex ? std::stoul(options.device) == i
                             : lower(info.name).find(lower(options.device)) != std::string::npos;
        if (!match) continue;
        if (!info.usable) {
          throw Error(fmt::format("--device {}: '{}' cannot run restir (missing: {})", options.device,
                                  info.name, info.missing), 2);
        }
        chosen = int(i);
      }
      if (chosen < 0) {
        throw Error(fmt::format("--device {}: no such device (see `restir devices`)", options.device), 2);
      }
    } else {
      int bestRank = 1 << 30;
      for (uint32_t i = 0; i < devices.size(); ++i) {
        DeviceInfo info = describe(devices[i], i);
        if (!info.usable) continue;
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(devices[i], &p);
        int rank = deviceTypeRank(p.deviceType);
        if (rank < bestRank) {
          bestRank = rank;
          chosen = int(i);
        }
      }
      if (chosen < 0) {
        throw Error("no Vulkan device with ray-tracing pipelines (VK_KHR_ray_tracing_pipeline and "
                    "VK_KHR_acceleration_structure) found; see `restir devices`");
      }
    }
    m_physicalDevice = devices[size_t(chosen)];
    m_info = describe(m_physicalDevice, uint32_t(chosen));
    m_queueFamily = examine(m_physicalDevice).queueFamily;

    // Properties.
    m_rtProperties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR;
    m_asProperties.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR;
    VkPhysicalDeviceMaintenance3Properties maintenance3{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES};
    m_rtProperties.pNext = &m_asProperties;
    m_asProperties.pNext = &maintenance3;
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props2.pNext = &m_rtProperties;
    vkGetPhysicalDeviceProperties2(m_physicalDevice, &props2);
    m_properties = props2.properties;
    m_maxMemoryAllocationSize = maintenance3.maxMemoryAllocationSize;
    m_rtProperties.pNext = nullptr;
    m_asProperties.pNext = nullptr;
    vkGetPhysicalDeviceMemoryProperties(m_physicalDevice, &m_memoryProperties);

    // Device with exactly the features restir uses.
    FeatureChain supported;
    vkGetPhysicalDeviceFeatures2(m_physicalDevice, &supported.features2);
    FeatureChain f;
    f.features2.features.shaderInt64 = VK_TRUE;
    f.features2.features.samplerAnisotropy = supported.features2.features.samplerAnisotropy;
    f.v12.bufferDeviceAddress = VK_TRUE;
    f.v12.descriptorIndexing = VK_TRUE;
    f.v12.runtimeDescriptorArray = VK_TRUE;
    f.v12.descriptorBindingPartiallyBound = VK_TRUE;
    f.v12.descriptorBindingVariableDescriptorCount = VK_TRUE;
    f.v12.shaderSampledImageArrayNonUniformIndexing = VK_TRUE;
    f.v12.scalarBlockLayout = VK_TRUE;
    f.v12.timelineSemaphore = VK_TRUE;
    f.v12.hostQueryReset = VK_TRUE;
    f.as.accelerationStructure = VK_TRUE;
    f.rt.rayTracingPipeline = VK_TRUE;

    std::vector<const char*> extensions = kRequiredDeviceExtensions;
    extensions.insert(extensions.end(), options.deviceExtensions.begin(), options.deviceExtensions.end());
    float priority = 1.0f;
    VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queueInfo.queueFamilyIndex = m_queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.pNext = &f.features2;
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    check(vkCreateDevice(m_physicalDevice, &info, nullptr, &m_device), "vkCreateDevice");
    vkGetDeviceQueue(m_device, m_queueFamily, 0, &m_queue);

    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = m_queueFamily;
    check(vkCreateCommandPool(m_device, &poolInfo, nullptr, &m_commandPool), "vkCreateCommandPool");

#define RESTIR_LOAD(member, name) \
  m_ext.member = reinterpret_cast<PFN_##name>(vkGetDeviceProcAddr(m_device, #name))
    RESTIR_LOAD(createAccelerationStructure, vkCreateAccelerationStructureKHR);
    RESTIR_LOAD(destroyAccelerationStructure, vkDestroyAccelerationStructureKHR);
    RESTIR_LOAD(getAccelerationStructureBuildSizes, vkGetAccelerationStructureBuildSizesKHR);
    RESTIR_LOAD(getAccelerationStructureDeviceAddress, vkGetAccelerationStructureDeviceAddressKHR);
    RESTIR_LOAD(cmdBuildAccelerationStructures, vkCmdBuildAccelerationStructuresKHR);
    RESTIR_LOAD(cmdCopyAccelerationStructure, vkCmdCopyAccelerationStructureKHR);
    RESTIR_LOAD(cmdWriteAccelerationStructuresProperties, vkCmdWriteAccelerationStructuresPropertiesKHR);
    RESTIR_LOAD(createRayTracingPipelines, vkCreateRayTracingPipelinesKHR);
    RESTIR_LOAD(getRayTracingShaderGroupHandles, vkGetRayTracingShaderGroupHandlesKHR);
    RESTIR_LOAD(cmdTraceRays, vkCmdTraceRaysKHR);
#undef RESTIR_LOAD
  } catch (...) {
    destroy();
    throw;
  }
}

Context::~Context() { destroy(); }

void Context::destroy() {
  if (m_device) {
    vkDeviceWaitIdle(m_device);
    if (m_commandPool) vkDestroyCommandPool(m_device, m_commandPool, nullptr);
    vkDestroyDevice(m_device, nullptr);
    m_device = VK_NULL_HANDLE;
  }
  if (m_messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(m_instance, m_messenger, nullptr);
    m_messenger = VK_NULL_HANDLE;
  }
  if (m_instance) {
    vkDestroyInstance(m_instance, nullptr);
    m_instance = VK_NULL_HANDLE;
  }
}

uint32_t Context::findMemoryType(uint32_t typeBits, VkMemoryPropertyFlags required) const {
  for (uint32_t i = 0; i < m_memoryProperties.memoryTypeCount; ++i) {
    if ((typeBits & (1u << i)) && (m_memoryProperties.memoryTypes[i].propertyFlags & required) == required) {
      return i;
    }
  }
  return ~0u;
}

void Context::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = m_commandPool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  check(vkAllocateCommandBuffers(m_device, &alloc, &cmd), "vkAllocateCommandBuffers");
  VkFence fence = VK_NULL_HANDLE;
  try {
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    record(cmd);
    check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    check(vkCreateFence(m_device, &fenceInfo, nullptr, &fence), "vkCreateFence");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    check(vkQueueSubmit(m_queue, 1, &submit, fence), "vkQueueSubmit");
    check(vkWaitForFences(m_device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  } catch (...) {
    if (fence) vkDestroyFence(m_device, fence, nullptr);
    vkFreeCommandBuffers(m_device, m_commandPool, 1, &cmd);
    throw;
  }
  vkDestroyFence(m_device, fence, nullptr);
  vkFreeCommandBuffers(m_device, m_commandPool, 1, &cmd);
}

void Context::setName(uint64_t handle, VkObjectType type, const std::string& name) const {
  if (!m_ext.setDebugUtilsObjectName) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = name.c_str();
  m_ext.setDebugUtilsObjectName(m_device, &info);
}

}  // namespace restir::vk
