#include "backends/vulkan/vk_context.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "backends/vulkan/vk_buffer.h"
#include "backends/vulkan/vk_check.h"

namespace gdmr {

void vk_debug_count_error(VkContext* ctx);  // the messenger's way into the private counter

const char* device_type_name(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

std::string VkDeviceFeatureSet::select(VkPhysicalDevice physical) {
  VkDeviceFeatureSet have;
  vkGetPhysicalDeviceFeatures2(physical, static_cast<VkPhysicalDeviceFeatures2*>(const_cast<void*>(have.chain())));
  *this = VkDeviceFeatureSet{};
  std::string missing;
  auto need = [&](VkBool32 has, VkBool32& enable, const char* name) {
    if (has)
      enable = VK_TRUE;
    else
      missing += missing.empty() ? name : std::string(", ") + name;
  };
  need(have.core.features.shaderFloat64, core.features.shaderFloat64, "shaderFloat64");
  need(have.core.features.shaderInt64, core.features.shaderInt64, "shaderInt64");
  need(have.v12.bufferDeviceAddress, v12.bufferDeviceAddress, "bufferDeviceAddress");
  // Optional: later passes use them when present and say so when not.
  v12.shaderBufferInt64Atomics = have.v12.shaderBufferInt64Atomics;
  v12.scalarBlockLayout = have.v12.scalarBlockLayout;
  v12.shaderSubgroupExtendedTypes = have.v12.shaderSubgroupExtendedTypes;
  return missing;
}

namespace {

// The instance every context and list_devices() start from. Vulkan 1.2 is the floor (buffer device address and
// the 1.2 feature structs are core there).
struct InstanceResult {
  VkInstance instance = VK_NULL_HANDLE;
  bool validation = false;
};

bool has_layer(const char* name) {
  uint32_t n = 0;
  if (vkEnumerateInstanceLayerProperties(&n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkLayerProperties> layers(n);
  if (vkEnumerateInstanceLayerProperties(&n, layers.data()) != VK_SUCCESS) return false;
  return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
    return std::strcmp(l.layerName, name) == 0;
  });
}

bool has_instance_extension(const char* name) {
  uint32_t n = 0;
  if (vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> exts(n);
  if (vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data()) != VK_SUCCESS) return false;
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

InstanceResult make_instance(bool want_validation) {
  uint32_t version = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion(&version) != VK_SUCCESS || version < VK_API_VERSION_1_2)
    throw VulkanError("no Vulkan device: the Vulkan loader supports only version " +
                      std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
                      std::to_string(VK_API_VERSION_MINOR(version)) + " (gdmr needs 1.2)");
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "gdmr";
  app.pEngineName = "gdmr";
  app.apiVersion = VK_API_VERSION_1_2;

  InstanceResult out;
  std::vector<const char*> layers, exts;
  if (want_validation) {
    if (has_layer(kValidationLayer)) {
      layers.push_back(kValidationLayer);
      out.validation = true;
      if (has_instance_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME)) exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    } else {
      std::fprintf(stderr, "gdmr: validation requested but %s is not installed; running without it\n",
                   kValidationLayer);
    }
  }
  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = static_cast<uint32_t>(exts.size());
  ci.ppEnabledExtensionNames = exts.data();
  const VkResult r = vkCreateInstance(&ci, nullptr, &out.instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    throw VulkanError(std::string("no Vulkan device: vkCreateInstance failed with ") + vk_result_name(r) +
                          " (no Vulkan 1.2 driver installed?)",
                      r);
  GDMR_VK_CHECK(r);
  return out;
}

std::vector<VkPhysicalDevice> enumerate(VkInstance instance) {
  uint32_t n = 0;
  GDMR_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
  std::vector<VkPhysicalDevice> devs(n);
  if (n > 0) GDMR_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, devs.data()));
  devs.resize(n);
  return devs;
}

// The queue family we run on: any with compute, preferring one that has timestamps.
int pick_queue_family(VkPhysicalDevice dev) {
  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(dev, &n, nullptr);
  std::vector<VkQueueFamilyProperties> fams(n);
  vkGetPhysicalDeviceQueueFamilyProperties(dev, &n, fams.data());
  int best = -1;
  for (uint32_t i = 0; i < n; ++i) {
    if (!(fams[i].queueFlags & VK_QUEUE_COMPUTE_BIT) || fams[i].queueCount == 0) continue;
    if (best < 0 || (fams[best].timestampValidBits == 0 && fams[i].timestampValidBits > 0)) best = static_cast<int>(i);
  }
  return best;
}

uint64_t largest_device_local_heap(VkPhysicalDevice dev) {
  VkPhysicalDeviceMemoryProperties mem;
  vkGetPhysicalDeviceMemoryProperties(dev, &mem);
  uint64_t best = 0;
  for (uint32_t i = 0; i < mem.memoryHeapCount; ++i)
    if (mem.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) best = std::max<uint64_t>(best, mem.memoryHeaps[i].size);
  return best;
}

VkDeviceInfo describe(VkPhysicalDevice dev, int index) {
  VkPhysicalDeviceProperties p;
  vkGetPhysicalDeviceProperties(dev, &p);
  VkDeviceInfo info;
  info.index = index;
  info.name = p.deviceName;
  info.type = p.deviceType;
  info.api_version = p.apiVersion;
  info.device_local_bytes = largest_device_local_heap(dev);
  if (p.apiVersion < VK_API_VERSION_1_2) {
    info.missing = "Vulkan 1.2 (device has " + std::to_string(VK_API_VERSION_MAJOR(p.apiVersion)) + "." +
                   std::to_string(VK_API_VERSION_MINOR(p.apiVersion)) + ")";
  } else {
    VkDeviceFeatureSet f;
    info.missing = f.select(dev);
    if (info.missing.empty() && pick_queue_family(dev) < 0) info.missing = "a compute queue";
  }
  info.suitable = info.missing.empty();
  return info;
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

std::string device_list_text(const std::vector<VkDeviceInfo>& infos) {
  std::string s;
  for (const VkDeviceInfo& d : infos) {
    s += "\n  " + std::to_string(d.index) + ": " + d.name + " (" + device_type_name(d.type) + ")";
    if (!d.suitable) s += " lacks " + d.missing;
  }
  return s.empty() ? std::string(" (none)") : s;
}

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
  const bool error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  std::fprintf(stderr, "gdmr vulkan %s: %s\n", error ? "error" : "warning", data->pMessage ? data->pMessage : "");
  if (error) vk_debug_count_error(static_cast<VkContext*>(user));
  return VK_FALSE;
}

}  // namespace

void vk_debug_count_error(VkContext* ctx) { ++ctx->validation_errors_; }

std::vector<VkDeviceInfo> VkContext::list_devices() {
  std::vector<VkDeviceInfo> out;
  InstanceResult inst;
  try {
    inst = make_instance(false);
  } catch (const VulkanError&) {
    return out;
  }
  try {
    const std::vector<VkPhysicalDevice> devs = enumerate(inst.instance);
    for (size_t i = 0; i < devs.size(); ++i) out.push_back(describe(devs[i], static_cast<int>(i)));
  } catch (const VulkanError&) {
    // a driver that fails enumeration lists as nothing, like no driver at all
  }
  vkDestroyInstance(inst.instance, nullptr);
  return out;
}

std::unique_ptr<VkContext> VkContext::create(const VkContextOptions& options) {
  const char* env_validation = std::getenv("GDMR_VK_VALIDATION");
  const bool want_validation = options.validation || (env_validation && std::strcmp(env_validation, "1") == 0);

  std::unique_ptr<VkContext> ctx(new VkContext());
  InstanceResult inst = make_instance(want_validation);
  ctx->instance_ = inst.instance;  // owned from here on: the destructor cleans up if anything below throws
  ctx->validation_ = inst.validation;
  if (ctx->validation_ && has_instance_extension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME)) {
    auto make = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(ctx->instance_, "vkCreateDebugUtilsMessengerEXT"));
    if (make) {
      VkDebugUtilsMessengerCreateInfoEXT mci{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
      mci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      mci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
      mci.pfnUserCallback = debug_callback;
      mci.pUserData = ctx.get();
      GDMR_VK_CHECK(make(ctx->instance_, &mci, nullptr, &ctx->messenger_));
    }
  }

  const std::vector<VkPhysicalDevice> devs = enumerate(ctx->instance_);
  std::vector<VkDeviceInfo> infos;
  for (size_t i = 0; i < devs.size(); ++i) infos.push_back(describe(devs[i], static_cast<int>(i)));
  if (devs.empty()) throw VulkanError("no Vulkan device: the Vulkan loader found no physical device");

  int index = options.device_index;
  std::string source = "device_index";
  if (index < 0) {
    if (const char* env = std::getenv("GDMR_VK_DEVICE"); env && *env) {
      char* end = nullptr;
      const long v = std::strtol(env, &end, 10);
      if (*end != '\0' || v < 0)
        throw VulkanError(std::string("GDMR_VK_DEVICE='") + env + "' is not a device index; devices seen:" +
                          device_list_text(infos));
      index = static_cast<int>(v);
      source = "GDMR_VK_DEVICE";
    }
  }
  if (index >= 0) {
    if (index >= static_cast<int>(devs.size()))
      throw VulkanError("no Vulkan device " + std::to_string(index) + " (" + source + "); devices seen:" +
                        device_list_text(infos));
    if (!infos[index].suitable)
      throw VulkanError("device " + std::to_string(index) + " (" + infos[index].name + ") lacks " +
                        infos[index].missing + "; devices seen:" + device_list_text(infos));
  } else {
    for (const VkDeviceInfo& d : infos)
      if (d.suitable && (index < 0 || type_rank(d.type) > type_rank(infos[index].type))) index = d.index;
    if (index < 0)
      throw VulkanError("no Vulkan device with shaderFloat64, shaderInt64 and bufferDeviceAddress; devices seen:" +
                        device_list_text(infos));
  }

  ctx->physical_ = devs[index];
  ctx->queue_family_ = static_cast<uint32_t>(pick_queue_family(ctx->physical_));
  VkDeviceFeatureSet features;
  features.select(ctx->physical_);
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = ctx->queue_family_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  dci.pNext = features.chain();
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  GDMR_VK_CHECK(vkCreateDevice(ctx->physical_, &dci, nullptr, &ctx->device_));
  vkGetDeviceQueue(ctx->device_, ctx->queue_family_, 0, &ctx->queue_);
  ctx->int64_atomics_ = features.v12.shaderBufferInt64Atomics;
  ctx->scalar_layout_ = features.v12.scalarBlockLayout;
  ctx->init_common();
  return ctx;
}

std::unique_ptr<VkContext> VkContext::adopt(VkInstance instance, VkPhysicalDevice physical, VkDevice device,
                                            uint32_t queue_family, VkQueue queue, const VkDeviceFeatureSet* enabled) {
  std::unique_ptr<VkContext> ctx(new VkContext());
  ctx->owns_ = false;
  ctx->instance_ = instance;
  ctx->physical_ = physical;
  ctx->device_ = device;
  ctx->queue_family_ = queue_family;
  ctx->queue_ = queue;
  if (enabled) {
    ctx->int64_atomics_ = enabled->v12.shaderBufferInt64Atomics;
    ctx->scalar_layout_ = enabled->v12.scalarBlockLayout;
  }
  ctx->init_common();
  return ctx;
}

void VkContext::init_common() {
  VkPhysicalDeviceVulkan11Properties p11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p11, {}};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  properties_ = p2.properties;
  name_ = properties_.deviceName;
  subgroup_size_ = p11.subgroupSize;
  max_allocation_bytes_ = p11.maxMemoryAllocationSize;
  vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
  device_local_bytes_ = largest_device_local_heap(physical_);

  uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, nullptr);
  std::vector<VkQueueFamilyProperties> fams(n);
  vkGetPhysicalDeviceQueueFamilyProperties(physical_, &n, fams.data());
  timestamp_bits_ = queue_family_ < n ? fams[queue_family_].timestampValidBits : 0;

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = queue_family_;
  GDMR_VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &pool_));
  once_ = std::make_unique<CommandBuffer>(*this);
}

VkContext::~VkContext() {
  if (device_ != VK_NULL_HANDLE) vkDeviceWaitIdle(device_);  // may report device loss: nothing to do about it here
  staging_.reset();
  once_.reset();
  if (pool_ != VK_NULL_HANDLE) vkDestroyCommandPool(device_, pool_, nullptr);
  if (!owns_) return;
  if (device_ != VK_NULL_HANDLE) vkDestroyDevice(device_, nullptr);
  if (messenger_ != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
  }
  if (instance_ != VK_NULL_HANDLE) vkDestroyInstance(instance_, nullptr);
}

uint32_t VkContext::find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                                     VkMemoryPropertyFlags preferred) const {
  uint32_t fallback = UINT32_MAX;
  for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    const VkMemoryPropertyFlags f = memory_.memoryTypes[i].propertyFlags;
    if ((f & required) != required) continue;
    if ((f & preferred) == preferred) return i;
    if (fallback == UINT32_MAX) fallback = i;
  }
  return fallback;
}

void VkContext::submit_and_wait(const std::function<void(VkCommandBuffer)>& record,
                                const std::function<void()>& while_running) {
  if (in_submit_)
    throw std::logic_error("VkContext::submit_and_wait re-entered (a transfer inside a recording callback?)");
  in_submit_ = true;
  struct Guard {
    bool& flag;
    ~Guard() { flag = false; }
  } guard{in_submit_};
  VkCommandBuffer cmd = once_->begin();
  record(cmd);
  once_->end();
  if (!while_running) return once_->submit_and_wait();
  once_->submit();
  try {
    while_running();
  } catch (...) {
    once_->wait();  // the command buffer must not be reused while the GPU still runs it
    throw;
  }
  once_->wait();
}

StagingBuffer& VkContext::staging() {
  if (!staging_)
    staging_ = std::make_unique<StagingBuffer>(*this, staging_bytes_ ? staging_bytes_ : StagingBuffer::kDefaultBytes);
  return *staging_;
}

void VkContext::set_staging_bytes(uint64_t bytes) {
  staging_bytes_ = bytes;
  staging_.reset();  // no transfer is in flight between calls: every transfer waits for its submit
}

// ---- CommandBuffer ----

CommandBuffer::CommandBuffer(VkContext& ctx) : ctx_(ctx) {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  GDMR_VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd_));
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  const VkResult r = vkCreateFence(ctx.device(), &fci, nullptr, &fence_);
  if (r != VK_SUCCESS) {
    vkFreeCommandBuffers(ctx.device(), ctx.pool_, 1, &cmd_);
    GDMR_VK_CHECK(r);
  }
}

CommandBuffer::~CommandBuffer() {
  if (pending_) (void)vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, UINT64_MAX);  // never free one in flight
  vkDestroyFence(ctx_.device(), fence_, nullptr);
  vkFreeCommandBuffers(ctx_.device(), ctx_.pool_, 1, &cmd_);
}

VkCommandBuffer CommandBuffer::begin() {
  wait();  // a buffer still executing may not be reset
  if (recording_) end();  // a recording abandoned by an exception: close it so the reset below is legal
  GDMR_VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  GDMR_VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
  recording_ = true;
  return cmd_;
}

void CommandBuffer::end() {
  recording_ = false;
  GDMR_VK_CHECK(vkEndCommandBuffer(cmd_));
}

void CommandBuffer::submit_and_wait() {
  submit();
  wait();
}

void CommandBuffer::submit() {
  if (pending_) throw std::logic_error("CommandBuffer::submit while the previous submit is pending");
  if (recording_) end();
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  GDMR_VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &si, fence_));
  pending_ = true;
}

void CommandBuffer::wait() {
  if (!pending_) return;
  pending_ = false;
  GDMR_VK_CHECK(vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, UINT64_MAX));
  GDMR_VK_CHECK(vkResetFences(ctx_.device(), 1, &fence_));
  if (ctx_.injected_result_ != VK_SUCCESS && ctx_.injected_after_-- == 0) {
    const VkResult injected = ctx_.injected_result_;
    ctx_.injected_result_ = VK_SUCCESS;
    throw_vk_error(injected, "vkWaitForFences(ctx_.device(), 1, &fence_, VK_TRUE, UINT64_MAX) [injected by a test]",
                   __FILE__, __LINE__);
  }
}

}  // namespace gdmr
