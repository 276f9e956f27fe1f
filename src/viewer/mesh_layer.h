// The mesh drawn once into an offscreen image and reused: redrawing millions of triangles every frame is what a
// software rasteriser (lavapipe) cannot afford, yet nothing in the picture changes while the user merely hovers,
// types or clicks in the panel. The app redraws the layer when the mesh, the display toggles, the window size or
// the view changed, and otherwise copies it into the swapchain image (one blit). While the view is being dragged or
// zoomed and a redraw is slow, the blit scales and shifts the old picture (a preview) until the view rests.
//
// Frames in flight need no host wait here: the layer's render pass has dependencies on earlier transfer reads, so a
// redraw on the queue waits for the previous frame's blit of the same image.
#pragma once
#include <vulkan/vulkan.h>

#include "camera.h"
#include "mesh_gpu_view.h"
#include "mesh_renderer.h"

namespace gdmr {

class GpuDevice;

class MeshLayer {
 public:
  MeshLayer(GpuDevice& gpu, VkFormat format);
  ~MeshLayer();
  MeshLayer(const MeshLayer&) = delete;
  MeshLayer& operator=(const MeshLayer&) = delete;

  // The render pass the mesh pipelines are built for (one colour attachment of `format`).
  VkRenderPass render_pass() const { return render_pass_; }
  // (Re)creates the image when the size changed; returns true when it did (the layer must then be redrawn).
  bool resize(VkExtent2D extent);
  // Records the mesh pass into the layer image, remembering the camera it was drawn with.
  void redraw(VkCommandBuffer cmd, const MeshRenderer& r, const DrawSource& src, const Camera& cam,
              const DrawToggles& toggles, const VkClearColorValue& background);
  // Blits the layer into `dst` (in TRANSFER_DST_OPTIMAL layout), mapped from the camera it was drawn with to
  // `cam`, clipped to cam's viewport.
  void composite(VkCommandBuffer cmd, VkImage dst, const Camera& cam) const;
  // Whether the layer shows exactly what `cam` looks at.
  bool matches(const Camera& cam) const { return valid_ && drawn_with_ == cam; }
  bool valid() const { return valid_; }
  bool has_size(VkExtent2D e) const { return image_ && e.width == extent_.width && e.height == extent_.height; }

 private:
  void destroy_image();
  GpuDevice& gpu_;
  VkFormat format_;
  VkRenderPass render_pass_ = VK_NULL_HANDLE;
  VkExtent2D extent_{};
  VkImage image_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkImageView view_ = VK_NULL_HANDLE;
  VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
  Camera drawn_with_;
  bool valid_ = false;
};

}  // namespace gdmr
