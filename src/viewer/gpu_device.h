// The one Vulkan device of the viewer: it presents to the window AND runs the compute passes. The viewer creates it
// itself (the engine's VkContext only creates headless devices) with the features gdmr's passes need
// (VkDeviceFeatureSet::select) plus the swapchain extension, on a queue family that can draw, compute and present,
// then hands it to the engine through VkContext::adopt. So the refinement writes the very buffers the vertex
// shaders read: drawing the mesh costs no copy at all.
#pragma once
#include <vulkan/vulkan.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "backends/vulkan/vk_context.h"

struct GLFWwindow;

namespace gdmr {

// Nothing to show on or nothing to compute with: no display, no Vulkan driver, no device that has what gdmr needs.
// main() maps it to its own exit status so that a test can tell "cannot run here" from "broken".
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GpuDevice {
 public:
  // Creates the instance (with the window system's extensions), the window's surface and the device.
  // Throws EnvironmentError when no device can present to the window with gdmr's features.
  GpuDevice(GLFWwindow* window, bool validation);
  ~GpuDevice();
  GpuDevice(const GpuDevice&) = delete;
  GpuDevice& operator=(const GpuDevice&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical() const { return physical_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  VkSurfaceKHR surface() const { return surface_; }
  // The engine's view of the same device (command pool, staging buffer); pass it to make_vulkan_backend.
  VkContext& context() { return *context_; }
  const std::string& name() const { return name_; }
  // Polygon mode LINE (the wireframe) needs fillModeNonSolid; without it the wireframe toggle is disabled.
  bool has_wireframe() const { return fill_mode_non_solid_; }
  uint32_t validation_messages() const { return validation_messages_; }

 private:
  void release();  // what the destructor does; also the clean-up before a constructor throws
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_debug(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                 VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                 void* self);
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkDeviceFeatureSet features_;
  bool fill_mode_non_solid_ = false;
  std::string name_;
  uint32_t validation_messages_ = 0;
  std::unique_ptr<VkContext> context_;
};

}  // namespace gdmr
