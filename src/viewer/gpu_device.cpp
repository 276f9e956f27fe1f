#include "gpu_device.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "backends/vulkan/vk_check.h"

namespace gdmr {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool has_layer(const char* name) {
  uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  return std::any_of(layers.begin(), layers.end(), [&](const auto& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool has_device_extension(VkPhysicalDevice dev, const char* name) {
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(dev, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(dev, nullptr, &n, exts.data());
  return std::any_of(exts.begin(), exts.end(), [&](const auto& e) { return std::strcmp(e.extensionName, name) == 0; });
}

int type_rank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

// A family that draws, computes and presents: the compute passes and the frame then share one queue, so ordering
// between them is plain submission order (no ownership transfers, no cross-queue semaphores).
int pick_family(VkPhysicalDevice dev, VkSurfaceKHR surface) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(dev, &n, nullptr);
  std::vector<VkQueueFamilyProperties> fams(n);
  vkGetPhysicalDeviceQueueFamilyProperties(dev, &n, fams.data());
  for (uint32_t i = 0; i < n; ++i) {
    const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((fams[i].queueFlags & need) != need || fams[i].queueCount == 0) continue;
    VkBool32 present = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(dev, i, surface, &present);
    if (present) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL GpuDevice::on_debug(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    std::fprintf(stderr, "gdmr-viewer: vulkan: %s\n", data->pMessage);
    ++static_cast<GpuDevice*>(self)->validation_messages_;
  }
  return VK_FALSE;
}

GpuDevice::GpuDevice(GLFWwindow* window, bool validation) {
  // --- instance ---------------------------------------------------------------------------------------------
  uint32_t version = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion(&version) != VK_SUCCESS || version < VK_API_VERSION_1_2)
    throw EnvironmentError("no Vulkan 1.2 loader");
  uint32_t glfw_count = 0;
  const char** glfw_exts = glfwGetRequiredInstanceExtensions(&glfw_count);
  if (!glfw_exts) throw EnvironmentError("no Vulkan driver for windows (GLFW found no Vulkan surface extension)");
  std::vector<const char*> exts(glfw_exts, glfw_exts + glfw_count);
  std::vector<const char*> layers;
  if (validation) {
    if (has_layer(kValidationLayer)) {
      layers.push_back(kValidationLayer);
      exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    } else {
      std::fprintf(stderr, "gdmr-viewer: %s is not installed; running without validation\n", kValidationLayer);
      validation = false;
    }
  }
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "gdmr-viewer";
  app.pEngineName = "gdmr";
  app.apiVersion = VK_API_VERSION_1_2;
  VkInstanceCreateInfo ici{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ici.pApplicationInfo = &app;
  ici.enabledExtensionCount = static_cast<uint32_t>(exts.size());
  ici.ppEnabledExtensionNames = exts.data();
  ici.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ici.ppEnabledLayerNames = layers.data();
  if (vkCreateInstance(&ici, nullptr, &instance_) != VK_SUCCESS)
    throw EnvironmentError("vkCreateInstance failed (no Vulkan driver installed?)");
  if (validation) {
    VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT;
    mci.pfnUserCallback = &GpuDevice::on_debug;
    mci.pUserData = this;
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (create) create(instance_, &mci, nullptr, &messenger_);
    std::fprintf(stderr, "gdmr-viewer: Vulkan validation layer on\n");
  }

  // --- surface ------------------------------------------------------------------------------------------------
  if (glfwCreateWindowSurface(instance_, window, nullptr, &surface_) != VK_SUCCESS) {
    release();
    throw EnvironmentError("cannot create a Vulkan surface for the window");
  }

  // --- physical device: the best type that presents and has gdmr's features ------------------------------------
  uint32_t n = 0;
  vkEnumeratePhysicalDevices(instance_, &n, nullptr);
  std::vector<VkPhysicalDevice> devs(n);
  if (n) vkEnumeratePhysicalDevices(instance_, &n, devs.data());
  std::string seen;
  int best_rank = -1, best_family = -1;
  for (VkPhysicalDevice d : devs) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    std::string why;
    VkDeviceFeatureSet f;
    const int family = pick_family(d, surface_);
    if (p.apiVersion < VK_API_VERSION_1_2)
      why = "Vulkan 1.2";
    else if (std::string missing = f.select(d); !missing.empty())
      why = missing;
    else if (!has_device_extension(d, VK_KHR_SWAPCHAIN_EXTENSION_NAME))
      why = "VK_KHR_swapchain";
    else if (family < 0)
      why = "a queue that draws, computes and presents to the window";
    seen += std::string(seen.empty() ? "" : "; ") + p.deviceName + (why.empty() ? " (usable)" : " (lacks " + why + ")");
    if (!why.empty() || type_rank(p.deviceType) <= best_rank) continue;
    best_rank = type_rank(p.deviceType);
    best_family = family;
    physical_ = d;
    features_ = f;
    name_ = p.deviceName;
  }
  if (physical_ == VK_NULL_HANDLE) {
    release();
    throw EnvironmentError("no Vulkan device can run gdmr and present to the window" +
                           (seen.empty() ? std::string(" (none found)") : " (" + seen + ")"));
  }
  queue_family_ = static_cast<uint32_t>(best_family);

  // --- device ---------------------------------------------------------------------------------------------------
  VkPhysicalDeviceFeatures have;
  vkGetPhysicalDeviceFeatures(physical_, &have);
  fill_mode_non_solid_ = have.fillModeNonSolid == VK_TRUE;
  features_.core.features.fillModeNonSolid = have.fillModeNonSolid;
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = queue_family_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  const char* dev_exts[] = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = features_.chain();
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = 1;
  dci.ppEnabledExtensionNames = dev_exts;
  if (const VkResult r = vkCreateDevice(physical_, &dci, nullptr, &device_); r != VK_SUCCESS) {
    release();
    throw EnvironmentError(std::string("vkCreateDevice failed on ") + name_ + ": " + vk_result_name(r));
  }
  vkGetDeviceQueue(device_, queue_family_, 0, &queue_);
  context_ = VkContext::adopt(instance_, physical_, device_, queue_family_, queue_, &features_);
}

GpuDevice::~GpuDevice() { release(); }

void GpuDevice::release() {
  context_.reset();  // waits for the device, frees its command pool and staging buffer
  if (device_) vkDestroyDevice(device_, nullptr);
  device_ = VK_NULL_HANDLE;
  if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
  surface_ = VK_NULL_HANDLE;
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  messenger_ = VK_NULL_HANDLE;
  if (instance_) vkDestroyInstance(instance_, nullptr);
  instance_ = VK_NULL_HANDLE;
}

}  // namespace gdmr
