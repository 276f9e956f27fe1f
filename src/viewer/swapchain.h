// The window's swapchain and the frame loop's Vulkan side: each frame clears the acquired image (left in
// TRANSFER_DST layout, ready for the mesh layer's blit), then one render pass loads it and draws the UI on top; two
// frames in flight (each with its own command buffer and fence), acquire/present, rebuilding on resize, and reading
// a presented image back for screenshots.
//
// Frames in flight read the engine's buffers, which a refinement step may reallocate (they grow on the device):
// the app calls wait_frames() before every step, so no command buffer that might still run refers to a buffer
// that is about to go.
#pragma once
#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <vector>

namespace gdmr {

class GpuDevice;
class Window;

// An RGBA8 picture, rows top to bottom.
struct Picture {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

class Swapchain {
 public:
  static constexpr uint32_t kFramesInFlight = 2;

  // vsync: FIFO presentation; otherwise MAILBOX or IMMEDIATE when the surface has them (for timing frames).
  Swapchain(GpuDevice& gpu, Window& window, bool vsync);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // Waits for this frame slot, acquires an image, starts recording and clears the image to `background`.
  // Returns VK_NULL_HANDLE when the swapchain was out of date and has been rebuilt: skip drawing this frame.
  VkCommandBuffer begin_frame(const VkClearColorValue& background);
  // The acquired image, in TRANSFER_DST_OPTIMAL layout until begin_render_pass().
  VkImage image() const { return images_[image_]; }
  void begin_render_pass();
  void end_render_pass();
  // Asks for this frame's image to be copied to host memory after the render pass; end_frame() then waits for the
  // frame and the picture is available from take_picture().
  void capture_this_frame() { capture_ = true; }
  // Submits and presents.
  void end_frame();
  // Blocks until no frame is in flight.
  void wait_frames();
  bool take_picture(Picture& out);
  // Whether the surface lets its images be copied from (screenshots).
  bool can_capture() const { return can_copy_; }

  VkRenderPass render_pass() const { return render_pass_; }
  VkExtent2D extent() const { return extent_; }
  uint32_t image_count() const { return static_cast<uint32_t>(images_.size()); }
  uint32_t min_image_count() const { return min_images_; }
  VkFormat format() const { return format_.format; }
  // Changes whenever the swapchain is rebuilt (so the UI layer knows to update its image count).
  uint32_t generation() const { return generation_; }
  VkPresentModeKHR present_mode() const { return present_mode_; }

 private:
  void create();
  void destroy_swapchain_objects();
  void rebuild();
  void read_back(VkCommandBuffer cmd);

  GpuDevice& gpu_;
  Window& window_;
  bool vsync_ = true;
  VkSurfaceFormatKHR format_{};
  VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkExtent2D extent_{};
  uint32_t min_images_ = 2;
  uint32_t generation_ = 0;
  bool can_copy_ = false;  // the images allow TRANSFER_SRC (screenshots)
  std::vector<VkImage> images_;
  std::vector<VkImageView> views_;
  std::vector<VkFramebuffer> framebuffers_;
  std::vector<VkSemaphore> render_done_;  // one per image: it is waited on by the present of that image
  VkRenderPass render_pass_ = VK_NULL_HANDLE;

  struct Frame {
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence done = VK_NULL_HANDLE;
    VkSemaphore acquired = VK_NULL_HANDLE;
  };
  std::array<Frame, kFramesInFlight> frames_{};
  uint32_t frame_ = 0;   // slot being recorded
  uint32_t image_ = 0;   // acquired image
  bool capture_ = false;

  // Screenshot readback.
  VkBuffer readback_ = VK_NULL_HANDLE;
  VkDeviceMemory readback_memory_ = VK_NULL_HANDLE;
  VkDeviceSize readback_bytes_ = 0;
  bool captured_ = false;
  Picture picture_;
};

}  // namespace gdmr
