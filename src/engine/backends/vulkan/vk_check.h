// Every Vulkan call that returns a VkResult goes through GDMR_VK_CHECK: a failure becomes an exception that names
// the call, the source line and the result, so a user report says what failed instead of "error -4".
// Device loss gets its own type because it means the GPU (or its driver) gave up — typically a shader faulted or
// ran past the driver's watchdog — and no later call on that device can succeed.
#pragma once
#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace gdmr {

// Any Vulkan failure (setup, allocation, submission).
class VulkanError : public std::runtime_error {
 public:
  VulkanError(const std::string& what, VkResult result = VK_ERROR_UNKNOWN)
      : std::runtime_error(what), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// VK_ERROR_DEVICE_LOST: the device is unusable from now on.
class DeviceLostError : public VulkanError {
 public:
  using VulkanError::VulkanError;
};

inline const char* vk_result_name(VkResult r) {
  switch (r) {
#define GDMR_VK_RESULT_CASE(x) \
  case x:                      \
    return #x;
    GDMR_VK_RESULT_CASE(VK_SUCCESS)
    GDMR_VK_RESULT_CASE(VK_NOT_READY)
    GDMR_VK_RESULT_CASE(VK_TIMEOUT)
    GDMR_VK_RESULT_CASE(VK_EVENT_SET)
    GDMR_VK_RESULT_CASE(VK_EVENT_RESET)
    GDMR_VK_RESULT_CASE(VK_INCOMPLETE)
    GDMR_VK_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    GDMR_VK_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    GDMR_VK_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    GDMR_VK_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    GDMR_VK_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    GDMR_VK_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    GDMR_VK_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    GDMR_VK_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    GDMR_VK_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    GDMR_VK_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    GDMR_VK_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    GDMR_VK_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    GDMR_VK_RESULT_CASE(VK_ERROR_UNKNOWN)
    GDMR_VK_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    GDMR_VK_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    GDMR_VK_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    GDMR_VK_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    GDMR_VK_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    GDMR_VK_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    GDMR_VK_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    GDMR_VK_RESULT_CASE(VK_SUBOPTIMAL_KHR)
    GDMR_VK_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    GDMR_VK_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
#undef GDMR_VK_RESULT_CASE
    default:
      return "VkResult(unknown)";
  }
}

[[noreturn]] inline void throw_vk_error(VkResult r, const char* call, const char* file, int line) {
  std::string msg = std::string(file) + ":" + std::to_string(line) + ": " + call + " failed: " + vk_result_name(r) +
                    " (" + std::to_string(static_cast<int>(r)) + ")";
  if (r == VK_ERROR_DEVICE_LOST)
    throw DeviceLostError("Vulkan device lost (a shader faulted, ran past the driver's watchdog, or the driver "
                          "reset the GPU): " + msg,
                          r);
  throw VulkanError(msg, r);
}

}  // namespace gdmr

// Evaluates `call` once; anything but VK_SUCCESS throws. (Calls that may legitimately return VK_INCOMPLETE or
// VK_TIMEOUT are checked by hand.)
#define GDMR_VK_CHECK(call)                                                      \
  do {                                                                           \
    const VkResult gdmr_vk_result_ = (call);                                     \
    if (gdmr_vk_result_ != VK_SUCCESS)                                           \
      ::gdmr::throw_vk_error(gdmr_vk_result_, #call, __FILE__, __LINE__);        \
  } while (0)
