#include "mesh_layer.h"

#include <algorithm>
#include <cmath>

#include "backends/vulkan/vk_check.h"
#include "gpu_device.h"

namespace gdmr {

MeshLayer::MeshLayer(GpuDevice& gpu, VkFormat format) : gpu_(gpu), format_(format) {
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(gpu_.physical(), format_, &fp);
  const VkFormatFeatureFlags need =
      VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT;
  if ((fp.optimalTilingFeatures & need) != need)
    throw EnvironmentError("the window's pixel format cannot be rendered offscreen and blitted on this device");

  VkAttachmentDescription colour{};
  colour.format = format_;
  colour.samples = VK_SAMPLE_COUNT_1_BIT;
  colour.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  colour.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  colour.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  colour.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  colour.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;  // every redraw starts from a clear
  colour.finalLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription sub{};
  sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  sub.colorAttachmentCount = 1;
  sub.pColorAttachments = &ref;
  VkSubpassDependency deps[2]{};
  // A redraw waits for earlier blits that read the image (possibly the previous frame's, still in flight).
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  // And the blits after it see what it drew.
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo rpi{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  rpi.attachmentCount = 1;
  rpi.pAttachments = &colour;
  rpi.subpassCount = 1;
  rpi.pSubpasses = &sub;
  rpi.dependencyCount = 2;
  rpi.pDependencies = deps;
  GDMR_VK_CHECK(vkCreateRenderPass(gpu_.device(), &rpi, nullptr, &render_pass_));
}

MeshLayer::~MeshLayer() {
  destroy_image();
  vkDestroyRenderPass(gpu_.device(), render_pass_, nullptr);
}

void MeshLayer::destroy_image() {
  VkDevice dev = gpu_.device();
  if (framebuffer_) vkDestroyFramebuffer(dev, framebuffer_, nullptr);
  if (view_) vkDestroyImageView(dev, view_, nullptr);
  if (image_) vkDestroyImage(dev, image_, nullptr);
  if (memory_) vkFreeMemory(dev, memory_, nullptr);
  framebuffer_ = VK_NULL_HANDLE;
  view_ = VK_NULL_HANDLE;
  image_ = VK_NULL_HANDLE;
  memory_ = VK_NULL_HANDLE;
  valid_ = false;
}

bool MeshLayer::resize(VkExtent2D extent) {
  if (image_ && extent.width == extent_.width && extent.height == extent_.height) return false;
  destroy_image();
  extent_ = extent;
  VkDevice dev = gpu_.device();
  VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ici.imageType = VK_IMAGE_TYPE_2D;
  ici.format = format_;
  ici.extent = {extent.width, extent.height, 1};
  ici.mipLevels = 1;
  ici.arrayLayers = 1;
  ici.samples = VK_SAMPLE_COUNT_1_BIT;
  ici.tiling = VK_IMAGE_TILING_OPTIMAL;
  ici.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  ici.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  GDMR_VK_CHECK(vkCreateImage(dev, &ici, nullptr, &image_));
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev, image_, &req);
  VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  mai.allocationSize = req.size;
  mai.memoryTypeIndex = gpu_.context().find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (mai.memoryTypeIndex == UINT32_MAX)
    mai.memoryTypeIndex = gpu_.context().find_memory_type(req.memoryTypeBits, 0);
  GDMR_VK_CHECK(vkAllocateMemory(dev, &mai, nullptr, &memory_));
  GDMR_VK_CHECK(vkBindImageMemory(dev, image_, memory_, 0));
  VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  vci.image = image_;
  vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
  vci.format = format_;
  vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  GDMR_VK_CHECK(vkCreateImageView(dev, &vci, nullptr, &view_));
  VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fci.renderPass = render_pass_;
  fci.attachmentCount = 1;
  fci.pAttachments = &view_;
  fci.width = extent.width;
  fci.height = extent.height;
  fci.layers = 1;
  GDMR_VK_CHECK(vkCreateFramebuffer(dev, &fci, nullptr, &framebuffer_));
  return true;
}

void MeshLayer::redraw(VkCommandBuffer cmd, const MeshRenderer& r, const DrawSource& src, const Camera& cam,
                       const DrawToggles& toggles, const VkClearColorValue& background) {
  VkClearValue cv{};
  cv.color = background;
  VkRenderPassBeginInfo rbi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rbi.renderPass = render_pass_;
  rbi.framebuffer = framebuffer_;
  rbi.renderArea = {{0, 0}, extent_};
  rbi.clearValueCount = 1;
  rbi.pClearValues = &cv;
  vkCmdBeginRenderPass(cmd, &rbi, VK_SUBPASS_CONTENTS_INLINE);
  r.draw(cmd, src, cam.transform(extent_.width, extent_.height), extent_, cam.view(), toggles);
  vkCmdEndRenderPass(cmd);
  drawn_with_ = cam;
  valid_ = true;
}

void MeshLayer::composite(VkCommandBuffer cmd, VkImage dst, const Camera& cam) const {
  if (!valid_) return;
  // Layer pixel (x, y) shows the world point drawn_with_.world_at(x, y), which `cam` puts at a * (x, y) + b.
  double wx, wy, bx, by;
  drawn_with_.world_at(0, 0, wx, wy);
  cam.pixel_at(wx, wy, bx, by);
  const double a = cam.pixels_per_unit() / drawn_with_.pixels_per_unit();
  const PixelRect& v = cam.view();
  // The layer's image in window pixels, clipped to the viewport and to the framebuffer.
  const double W = extent_.width, H = extent_.height;
  const double dx0 = std::max({bx, v.x, 0.0}), dy0 = std::max({by, v.y, 0.0});
  const double dx1 = std::min({bx + a * W, v.x + v.w, W}), dy1 = std::min({by + a * H, v.y + v.h, H});
  const int32_t ix0 = static_cast<int32_t>(std::floor(dx0)), iy0 = static_cast<int32_t>(std::floor(dy0));
  const int32_t ix1 = static_cast<int32_t>(std::ceil(dx1)), iy1 = static_cast<int32_t>(std::ceil(dy1));
  if (ix1 <= ix0 || iy1 <= iy0) return;
  auto src = [&](double d, double b, double limit) {
    return static_cast<int32_t>(std::clamp(std::lround((d - b) / a), 0L, static_cast<long>(limit)));
  };
  VkImageBlit blit{};
  blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  blit.dstSubresource = blit.srcSubresource;
  blit.srcOffsets[0] = {src(ix0, bx, W), src(iy0, by, H), 0};
  blit.srcOffsets[1] = {src(ix1, bx, W), src(iy1, by, H), 1};
  blit.dstOffsets[0] = {ix0, iy0, 0};
  blit.dstOffsets[1] = {ix1, iy1, 1};
  if (blit.srcOffsets[1].x <= blit.srcOffsets[0].x || blit.srcOffsets[1].y <= blit.srcOffsets[0].y) return;
  // Nearest: an exact copy when the view is the one drawn, and no format feature needed beyond BLIT_SRC/DST.
  vkCmdBlitImage(cmd, image_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit,
                 VK_FILTER_NEAREST);
}

}  // namespace gdmr
