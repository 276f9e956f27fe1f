// Shared by the Vulkan tests: one backend (context + compiled pipelines) per test binary, because creating the
// pipelines costs seconds on lavapipe; Backend::load() resets it for every use.
#pragma once
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "backends/vulkan/vk_backend.h"
#include "backends/vulkan/vk_context.h"

namespace gdmr {

// One bare context for the tests of the Vulkan foundation (device creation and shader compilation are the slow
// part on lavapipe), or nullptr with the reason in `why`.
inline VkContext* shared_context(std::string& why) {
  static std::unique_ptr<VkContext> ctx;
  static std::string error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      ctx = VkContext::create();
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  why = error;
  return ctx.get();
}

// The shared Vulkan backend, or nullptr (with the reason in `why`) when this machine has no usable Vulkan device.
inline VulkanBackendApi* shared_vulkan_backend(std::string* why = nullptr) {
  static std::unique_ptr<VulkanBackendApi> backend;
  static std::string failure;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      backend = make_vulkan_backend();
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  if (why) *why = failure;
  return backend.get();
}

#define GDMR_REQUIRE_VULKAN(var)                                              \
  std::string vk_skip_reason_;                                                \
  VulkanBackendApi* var = shared_vulkan_backend(&vk_skip_reason_);            \
  if (!var) GTEST_SKIP() << "no usable Vulkan device: " << vk_skip_reason_

}  // namespace gdmr
