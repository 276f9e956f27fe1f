// The Vulkan compute backend: the refinement passes as GLSL compute shaders (shaders/*.comp) over device-resident
// SoA mesh buffers; the host selects the independent sets (the paper's method). The mesh stays on the GPU from
// load() to fetch().
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk_pipeline.h"
#include "../../refine/backend.h"
#include "../../refine/pass_profile.h"

namespace gdmr {

class VkContext;

struct VulkanBackendOptions {
  int device_index = -1;          // -1: GDMR_VK_DEVICE, else the best device (discrete first)
  VkContext* context = nullptr;   // use this context (a viewer's) instead of creating one; not owned
  bool profile = false;           // GPU timestamps per pass (--profile)
  uint64_t memory_budget = 0;     // bytes of device memory the backend may hold (--gpu-memory); 0: no limit
};

class VulkanBackendApi : public Backend {
 public:
  virtual const VkContext& context() const = 0;
  virtual std::vector<PassProfile> profile() const = 0;
  // Bytes of device memory held by the mesh and work buffers now.
  virtual uint64_t device_bytes() const = 0;
  // The most device memory the backend held at once since the last load (old blocks awaiting their copy into a
  // grown buffer included).
  virtual uint64_t peak_device_bytes() const = 0;
  // A mesh or work buffer (GDMR_BUF_* in core/layout.h), for a viewer that draws straight from the device
  // arrays. Valid until the next pass (buffers are reallocated when they grow).
  virtual VkBuffer buffer(uint32_t which) const = 0;
  virtual VkDeviceAddress buffer_address(uint32_t which) const = 0;
};

// Throws VulkanError when there is no suitable device.
std::unique_ptr<VulkanBackendApi> make_vulkan_backend(const VulkanBackendOptions& opt = {});

}  // namespace gdmr
