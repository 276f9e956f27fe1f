// The Vulkan device the compute backend runs on: instance, physical device, logical device, one compute queue,
// and the command submission helpers every pass uses. Headless (no surface); a viewer that owns a device for its
// window hands it in through adopt() instead.
//
// Every buffer is reached through its device address (VK_KHR_buffer_device_address, core in 1.2), so the context
// requires bufferDeviceAddress; the predicates need shaderFloat64 and shaderInt64. A device without them is
// reported by name, never used.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gdmr {

class StagingBuffer;

struct VkContextOptions {
  // Index into vkEnumeratePhysicalDevices' order (what list_devices() prints). -1: the env var GDMR_VK_DEVICE
  // if set, else the best suitable device (discrete > integrated > virtual > cpu).
  int device_index = -1;
  // Enable VK_LAYER_KHRONOS_validation when present. The env var GDMR_VK_VALIDATION=1 turns it on too.
  bool validation = false;
};

// What list_devices() reports for one physical device.
struct VkDeviceInfo {
  int index = 0;
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t api_version = 0;
  uint64_t device_local_bytes = 0;  // largest DEVICE_LOCAL heap
  bool suitable = false;
  std::string missing;  // when not suitable: what it lacks, e.g. "shaderFloat64"
};

const char* device_type_name(VkPhysicalDeviceType t);

// The device features gdmr enables: required ones (shaderFloat64, shaderInt64, bufferDeviceAddress) and optional
// ones the device has (64-bit buffer atomics, scalar block layout, subgroup extended types). A viewer that creates
// its own device fills one with select() and passes chain() as VkDeviceCreateInfo::pNext, then adopt()s it.
struct VkDeviceFeatureSet {
  VkPhysicalDeviceFeatures2 core{};
  VkPhysicalDeviceVulkan12Features v12{};
  VkDeviceFeatureSet() {
    core.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    v12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
  }
  // Sets the features to enable on `physical`. Returns "" when every required feature is there, else the
  // missing ones ("shaderFloat64, bufferDeviceAddress").
  std::string select(VkPhysicalDevice physical);
  // core -> v12, re-linked on every call so a copied set is safe to pass.
  const void* chain() {
    core.pNext = &v12;
    v12.pNext = nullptr;
    return &core;
  }
};

class VkContext {
 public:
  // Throws VulkanError ("no Vulkan device ...", "device X lacks shaderFloat64 ...") listing the devices seen.
  static std::unique_ptr<VkContext> create(const VkContextOptions& options = {});

  // Wraps a device someone else created (the viewer). The caller keeps ownership of instance and device, and must
  // have enabled Vulkan 1.2 bufferDeviceAddress plus shaderFloat64 and shaderInt64 on it; the context only makes
  // its own command pool, fence and staging buffer.
  // `enabled`: the features the device was created with (nullptr: only the required ones are assumed).
  static std::unique_ptr<VkContext> adopt(VkInstance instance, VkPhysicalDevice physical, VkDevice device,
                                          uint32_t queue_family, VkQueue queue,
                                          const VkDeviceFeatureSet* enabled = nullptr);

  // Every physical device with what it lacks for gdmr, for `gdmr --list-devices`. Empty when there is no Vulkan
  // loader or driver at all.
  static std::vector<VkDeviceInfo> list_devices();

  ~VkContext();
  VkContext(const VkContext&) = delete;
  VkContext& operator=(const VkContext&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }

  const std::string& device_name() const { return name_; }
  bool is_cpu() const { return properties_.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
  const VkPhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }
  uint32_t subgroup_size() const { return subgroup_size_; }
  uint64_t max_allocation_bytes() const { return max_allocation_bytes_; }
  uint64_t device_local_bytes() const { return device_local_bytes_; }
  // 64-bit integer atomics on storage buffers (shaderBufferInt64Atomics): enabled when the device has them.
  bool has_int64_atomics() const { return int64_atomics_; }
  // GL_EXT_scalar_block_layout in buffer-reference blocks (e.g. tightly packed uvec3 arrays).
  bool has_scalar_block_layout() const { return scalar_layout_; }
  // Timestamps on the compute queue; 0 valid bits means none (Profiler then reports nothing).
  uint32_t timestamp_valid_bits() const { return timestamp_bits_; }
  double timestamp_period_ns() const { return properties_.limits.timestampPeriod; }
  bool validation_enabled() const { return validation_; }
  // Validation-layer errors reported so far (always 0 without validation).
  uint32_t validation_errors() const { return validation_errors_; }

  // Memory type with all `required` flags among `type_bits`, preferring one that also has `preferred`;
  // UINT32_MAX when there is none.
  uint32_t find_memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred = 0) const;

  // Records `record` into the context's one-shot command buffer, submits it and waits for it to finish; with
  // `while_running`, calls it between the submit and the wait (host work that overlaps the GPU's).
  // Not re-entrant: `record` must not itself transfer (upload/download/fill/grow) — use a CommandBuffer.
  void submit_and_wait(const std::function<void(VkCommandBuffer)>& record,
                       const std::function<void()>& while_running = {});

  // The host-visible buffer VkBufferBox::upload/download stream through (created on first use, 32 MiB unless
  // set_staging_bytes chose otherwise; bigger transfers go in chunks of that size).
  StagingBuffer& staging();
  void set_staging_bytes(uint64_t bytes);

  // Fault injection for the tests of the error paths (a real device loss cannot be provoked on demand): the
  // submit `after` submits from now runs as usual, and then its fence wait reports `result`, as a device that
  // faulted or was reset reports VK_ERROR_DEVICE_LOST. Fires once.
  void inject_wait_failure(VkResult result, uint32_t after = 0) {
    injected_result_ = result;
    injected_after_ = after;
  }

 private:
  friend class CommandBuffer;
  friend void vk_debug_count_error(VkContext*);
  VkContext() = default;
  void init_common();  // properties, command pool, fence; after device_ and queue_ exist

  VkInstance instance_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  bool owns_ = true;  // false after adopt(): instance and device belong to the caller
  bool validation_ = false;
  bool int64_atomics_ = false;
  bool scalar_layout_ = false;
  uint32_t validation_errors_ = 0;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;

  std::string name_;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  uint32_t subgroup_size_ = 0;
  uint32_t timestamp_bits_ = 0;
  uint64_t max_allocation_bytes_ = 0;
  uint64_t device_local_bytes_ = 0;

  VkCommandPool pool_ = VK_NULL_HANDLE;
  std::unique_ptr<class CommandBuffer> once_;  // reused by submit_and_wait
  bool in_submit_ = false;
  VkResult injected_result_ = VK_SUCCESS;  // inject_wait_failure: armed while not VK_SUCCESS
  uint32_t injected_after_ = 0;
  std::unique_ptr<StagingBuffer> staging_;
  uint64_t staging_bytes_ = 0;  // 0: StagingBuffer's default
};

// A primary command buffer with its own fence, for recording many dispatches into one submit. Recorded with
// begin()/end(); submit_and_wait() may be called again without re-recording (the buffer is not one-time-submit),
// or begin() starts a new recording.
class CommandBuffer {
 public:
  explicit CommandBuffer(VkContext& ctx);
  ~CommandBuffer();
  CommandBuffer(const CommandBuffer&) = delete;
  CommandBuffer& operator=(const CommandBuffer&) = delete;

  VkCommandBuffer begin();  // resets the buffer and starts recording
  void end();
  void submit_and_wait();   // submits the recorded commands and blocks until the GPU is done
  // The two halves of submit_and_wait, for overlapping host work with the GPU's: submit() returns at once, wait()
  // blocks until that submit is done (a no-op when none is pending). One submit pending at a time.
  void submit();
  void wait();
  VkCommandBuffer handle() const { return cmd_; }

 private:
  VkContext& ctx_;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  bool recording_ = false;
  bool pending_ = false;  // submitted, not yet waited for
};

}  // namespace gdmr
