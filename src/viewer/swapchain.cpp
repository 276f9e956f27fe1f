#include "swapchain.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "backends/vulkan/vk_check.h"
#include "gpu_device.h"
#include "window.h"

namespace gdmr {

namespace {

// UNORM, not SRGB: the quality ramp and ImGui's colours are meant as written (the CLI's PNGs use the same bytes),
// and a screenshot then holds exactly the colours the shaders produced.
VkSurfaceFormatKHR choose_format(VkPhysicalDevice dev, VkSurfaceKHR surface) {
  uint32_t n = 0;
  vkGetPhysicalDeviceSurfaceFormatsKHR(dev, surface, &n, nullptr);
  std::vector<VkSurfaceFormatKHR> formats(n);
  vkGetPhysicalDeviceSurfaceFormatsKHR(dev, surface, &n, formats.data());
  if (formats.empty()) throw EnvironmentError("the window surface offers no pixel format");
  for (VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
    for (const auto& f : formats)
      if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
  return formats[0];
}

VkPresentModeKHR choose_present_mode(VkPhysicalDevice dev, VkSurfaceKHR surface, bool vsync) {
  if (vsync) return VK_PRESENT_MODE_FIFO_KHR;  // always there
  uint32_t n = 0;
  vkGetPhysicalDeviceSurfacePresentModesKHR(dev, surface, &n, nullptr);
  std::vector<VkPresentModeKHR> modes(n);
  vkGetPhysicalDeviceSurfacePresentModesKHR(dev, surface, &n, modes.data());
  for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    if (std::find(modes.begin(), modes.end(), want) != modes.end()) return want;
  return VK_PRESENT_MODE_FIFO_KHR;
}

uint32_t find_memory(VkPhysicalDevice dev, uint32_t bits, VkMemoryPropertyFlags flags) {
  VkPhysicalDeviceMemoryProperties mem;
  vkGetPhysicalDeviceMemoryProperties(dev, &mem);
  for (uint32_t i = 0; i < mem.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mem.memoryTypes[i].propertyFlags & flags) == flags) return i;
  throw VulkanError("no host-visible memory for the screenshot buffer");
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags src_access,
                   VkAccessFlags dst_access, VkPipelineStageFlags src_stage, VkPipelineStageFlags dst_stage) {
  VkImageMemoryBarrier b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace

Swapchain::Swapchain(GpuDevice& gpu, Window& window, bool vsync) : gpu_(gpu), window_(window), vsync_(vsync) {
  VkDevice dev = gpu_.device();
  format_ = choose_format(gpu_.physical(), gpu_.surface());
  present_mode_ = choose_present_mode(gpu_.physical(), gpu_.surface(), vsync_);

  VkAttachmentDescription colour{};
  colour.format = format_.format;
  colour.samples = VK_SAMPLE_COUNT_1_BIT;
  colour.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // cleared and composited with transfers before the pass
  colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  colour.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  colour.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  colour.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  colour.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &ref;
  // The UI is drawn over what the clear and the mesh layer's blit wrote.
  VkSubpassDependency dep{};
  dep.srcSubpass = VK_SUBPASS_EXTERNAL;
  dep.dstSubpass = 0;
  dep.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  dep.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rpi.attachmentCount = 1;
  rpi.pAttachments = &colour;
  rpi.subpassCount = 1;
  rpi.pSubpasses = &sub;
  rpi.dependencyCount = 1;
  rpi.pDependencies = &dep;
  GDMR_VK_CHECK(vkCreateRenderPass(dev, &rpi, nullptr, &render_pass_));

  for (Frame& f : frames_) {
    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = gpu_.queue_family();
    GDMR_VK_CHECK(vkCreateCommandPool(dev, &pci, nullptr, &f.pool));
    VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    ai.commandPool = f.pool;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    GDMR_VK_CHECK(vkAllocateCommandBuffers(dev, &ai, &f.cmd));
    VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;  // the first wait on a slot must not block
    GDMR_VK_CHECK(vkCreateFence(dev, &fci, nullptr, &f.done));
    VkSemaphoreCreateInfo sci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    GDMR_VK_CHECK(vkCreateSemaphore(dev, &sci, nullptr, &f.acquired));
  }
  create();
}

Swapchain::~Swapchain() {
  VkDevice dev = gpu_.device();
  vkDeviceWaitIdle(dev);
  destroy_swapchain_objects();
  if (swapchain_) vkDestroySwapchainKHR(dev, swapchain_, nullptr);
  for (Frame& f : frames_) {
    vkDestroySemaphore(dev, f.acquired, nullptr);
    vkDestroyFence(dev, f.done, nullptr);
    vkDestroyCommandPool(dev, f.pool, nullptr);
  }
  vkDestroyRenderPass(dev, render_pass_, nullptr);
  if (readback_) vkDestroyBuffer(dev, readback_, nullptr);
  if (readback_memory_) vkFreeMemory(dev, readback_memory_, nullptr);
}

void Swapchain::create() {
  VkDevice dev = gpu_.device();
  VkSurfaceCapabilitiesKHR caps;
  GDMR_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(gpu_.physical(), gpu_.surface(), &caps));
  if (caps.currentExtent.width != std::numeric_limits<uint32_t>::max()) {
    extent_ = caps.currentExtent;
  } else {
    auto [w, h] = window_.framebuffer_size();
    extent_.width = std::clamp<uint32_t>(static_cast<uint32_t>(w), caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height =
        std::clamp<uint32_t>(static_cast<uint32_t>(h), caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  min_images_ = std::max<uint32_t>(caps.minImageCount + 1, 2);
  if (caps.maxImageCount > 0) min_images_ = std::min(min_images_, caps.maxImageCount);
  can_copy_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
  if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
    throw EnvironmentError("the window's images cannot be written by transfers (no TRANSFER_DST usage)");

  VkSwapchainCreateInfoKHR sci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  sci.surface = gpu_.surface();
  sci.minImageCount = min_images_;
  sci.imageFormat = format_.format;
  sci.imageColorSpace = format_.colorSpace;
  sci.imageExtent = extent_;
  sci.imageArrayLayers = 1;
  sci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                   (can_copy_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
  sci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  sci.preTransform = caps.currentTransform;
  sci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                           ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                           : static_cast<VkCompositeAlphaFlagBitsKHR>(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
  sci.presentMode = present_mode_;
  sci.clipped = VK_TRUE;
  VkSwapchainKHR old = swapchain_;
  sci.oldSwapchain = old;
  GDMR_VK_CHECK(vkCreateSwapchainKHR(dev, &sci, nullptr, &swapchain_));
  if (old) vkDestroySwapchainKHR(dev, old, nullptr);

  uint32_t n = 0;
  GDMR_VK_CHECK(vkGetSwapchainImagesKHR(dev, swapchain_, &n, nullptr));
  images_.resize(n);
  GDMR_VK_CHECK(vkGetSwapchainImagesKHR(dev, swapchain_, &n, images_.data()));
  views_.resize(n);
  framebuffers_.resize(n);
  render_done_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = images_[i];
    vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vci.format = format_.format;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    GDMR_VK_CHECK(vkCreateImageView(dev, &vci, nullptr, &views_[i]));
    VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fci.renderPass = render_pass_;
    fci.attachmentCount = 1;
    fci.pAttachments = &views_[i];
    fci.width = extent_.width;
    fci.height = extent_.height;
    fci.layers = 1;
    GDMR_VK_CHECK(vkCreateFramebuffer(dev, &fci, nullptr, &framebuffers_[i]));
    VkSemaphoreCreateInfo semi{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    GDMR_VK_CHECK(vkCreateSemaphore(dev, &semi, nullptr, &render_done_[i]));
  }
  ++generation_;
}

void Swapchain::destroy_swapchain_objects() {
  VkDevice dev = gpu_.device();
  for (VkFramebuffer f : framebuffers_) vkDestroyFramebuffer(dev, f, nullptr);
  for (VkImageView v : views_) vkDestroyImageView(dev, v, nullptr);
  for (VkSemaphore s : render_done_) vkDestroySemaphore(dev, s, nullptr);
  framebuffers_.clear();
  views_.clear();
  render_done_.clear();
  images_.clear();
}

void Swapchain::rebuild() {
  window_.wait_while_minimised();
  vkDeviceWaitIdle(gpu_.device());
  destroy_swapchain_objects();
  create();
}

VkCommandBuffer Swapchain::begin_frame(const VkClearColorValue& background) {
  Frame& f = frames_[frame_];
  GDMR_VK_CHECK(vkWaitForFences(gpu_.device(), 1, &f.done, VK_TRUE, UINT64_MAX));
  auto [w, h] = window_.framebuffer_size();
  if (static_cast<uint32_t>(w) != extent_.width || static_cast<uint32_t>(h) != extent_.height) {
    rebuild();
    return VK_NULL_HANDLE;
  }
  const VkResult r = vkAcquireNextImageKHR(gpu_.device(), swapchain_, UINT64_MAX, f.acquired, VK_NULL_HANDLE, &image_);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    rebuild();
    return VK_NULL_HANDLE;
  }
  if (r != VK_SUBOPTIMAL_KHR) GDMR_VK_CHECK(r);
  GDMR_VK_CHECK(vkResetFences(gpu_.device(), 1, &f.done));
  GDMR_VK_CHECK(vkResetCommandBuffer(f.cmd, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  GDMR_VK_CHECK(vkBeginCommandBuffer(f.cmd, &bi));
  // The acquire semaphore is waited on at the transfer stage (end_frame), which this barrier chains to.
  image_barrier(f.cmd, images_[image_], VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdClearColorImage(f.cmd, images_[image_], VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &background, 1, &all);
  return f.cmd;
}

void Swapchain::begin_render_pass() {
  VkRenderPassBeginInfo rbi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rbi.renderPass = render_pass_;
  rbi.framebuffer = framebuffers_[image_];
  rbi.renderArea = {{0, 0}, extent_};
  vkCmdBeginRenderPass(frames_[frame_].cmd, &rbi, VK_SUBPASS_CONTENTS_INLINE);
}

void Swapchain::end_render_pass() { vkCmdEndRenderPass(frames_[frame_].cmd); }

void Swapchain::read_back(VkCommandBuffer cmd) {
  VkDevice dev = gpu_.device();
  const VkDeviceSize bytes = VkDeviceSize(extent_.width) * extent_.height * 4;
  if (bytes > readback_bytes_) {
    if (readback_) vkDestroyBuffer(dev, readback_, nullptr);
    if (readback_memory_) vkFreeMemory(dev, readback_memory_, nullptr);
    VkBufferCreateInfo bci{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    bci.size = bytes;
    bci.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    GDMR_VK_CHECK(vkCreateBuffer(dev, &bci, nullptr, &readback_));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(dev, readback_, &req);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    mai.allocationSize = req.size;
    mai.memoryTypeIndex = find_memory(gpu_.physical(), req.memoryTypeBits,
                                      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    GDMR_VK_CHECK(vkAllocateMemory(dev, &mai, nullptr, &readback_memory_));
    GDMR_VK_CHECK(vkBindBufferMemory(dev, readback_, readback_memory_, 0));
    readback_bytes_ = bytes;
  }
  VkImage image = images_[image_];
  image_barrier(cmd, image, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {extent_.width, extent_.height, 1};
  vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_, 1, &region);
  image_barrier(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                VK_ACCESS_TRANSFER_READ_BIT, 0, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
  VkBufferMemoryBarrier bb{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
  bb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  bb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  bb.srcQueueFamilyIndex = bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  bb.buffer = readback_;
  bb.size = VK_WHOLE_SIZE;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &bb, 0,
                       nullptr);
}

void Swapchain::end_frame() {
  Frame& f = frames_[frame_];
  const bool capture = capture_ && can_copy_;
  capture_ = false;
  if (capture) read_back(f.cmd);
  GDMR_VK_CHECK(vkEndCommandBuffer(f.cmd));
  const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;  // the clear is the image's first use
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.waitSemaphoreCount = 1;
  si.pWaitSemaphores = &f.acquired;
  si.pWaitDstStageMask = &wait_stage;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &f.cmd;
  si.signalSemaphoreCount = 1;
  si.pSignalSemaphores = &render_done_[image_];
  GDMR_VK_CHECK(vkQueueSubmit(gpu_.queue(), 1, &si, f.done));

  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &render_done_[image_];
  pi.swapchainCount = 1;
  pi.pSwapchains = &swapchain_;
  pi.pImageIndices = &image_;
  const VkResult r = vkQueuePresentKHR(gpu_.queue(), &pi);

  if (capture) {
    GDMR_VK_CHECK(vkWaitForFences(gpu_.device(), 1, &f.done, VK_TRUE, UINT64_MAX));
    picture_.width = static_cast<int>(extent_.width);
    picture_.height = static_cast<int>(extent_.height);
    picture_.rgba.resize(size_t(extent_.width) * extent_.height * 4);
    void* p = nullptr;
    GDMR_VK_CHECK(vkMapMemory(gpu_.device(), readback_memory_, 0, VK_WHOLE_SIZE, 0, &p));
    std::memcpy(picture_.rgba.data(), p, picture_.rgba.size());
    vkUnmapMemory(gpu_.device(), readback_memory_);
    const bool bgra = format_.format == VK_FORMAT_B8G8R8A8_UNORM || format_.format == VK_FORMAT_B8G8R8A8_SRGB;
    for (size_t i = 0; i < picture_.rgba.size(); i += 4) {
      if (bgra) std::swap(picture_.rgba[i], picture_.rgba[i + 2]);
      picture_.rgba[i + 3] = 255;  // the window is opaque whatever alpha the UI left in the image
    }
    captured_ = true;
  }
  frame_ = (frame_ + 1) % kFramesInFlight;
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR)
    rebuild();
  else
    GDMR_VK_CHECK(r);
}

void Swapchain::wait_frames() {
  VkFence fences[kFramesInFlight];
  for (uint32_t i = 0; i < kFramesInFlight; ++i) fences[i] = frames_[i].done;
  GDMR_VK_CHECK(vkWaitForFences(gpu_.device(), kFramesInFlight, fences, VK_TRUE, UINT64_MAX));
}

bool Swapchain::take_picture(Picture& out) {
  if (!captured_) return false;
  out = std::move(picture_);
  picture_ = {};
  captured_ = false;
  return true;
}

}  // namespace gdmr
