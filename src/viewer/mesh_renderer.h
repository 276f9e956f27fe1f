// Draws the mesh from device buffers inside the frame's render pass: triangles filled by smallest angle, an
// optional wireframe, input segments as thick screen-space quads (drawn indirect: their count never leaves the
// GPU) and the last iteration's candidate markers. No vertex or index buffers: every vertex shader fetches what it
// needs through buffer device addresses (shaders/draw_common.glsl), so the engine's arrays are drawn as they are.
#pragma once
#include <vulkan/vulkan.h>

#include "camera.h"
#include "mesh_gpu_view.h"

namespace gdmr {

class GpuDevice;

struct DrawToggles {
  bool fill = true;
  bool wireframe = false;
  bool segments = true;
  bool markers = true;
  float segment_width_px = 3.0f;
  float marker_size_px = 9.0f;
  bool operator==(const DrawToggles&) const = default;
};

class MeshRenderer {
 public:
  MeshRenderer(GpuDevice& gpu, VkRenderPass render_pass);
  ~MeshRenderer();
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  // Before the render pass: makes the compute passes' and uploads' writes visible to the vertex shaders and the
  // indirect draw.
  void prepare(VkCommandBuffer cmd) const;
  // Inside the render pass. `view` is the part of the framebuffer the mesh may cover (scissor).
  void draw(VkCommandBuffer cmd, const DrawSource& src, const ClipTransform& t, VkExtent2D extent,
            const PixelRect& view, const DrawToggles& toggles) const;
  bool has_wireframe() const { return wire_ != VK_NULL_HANDLE; }

 private:
  VkPipeline make_pipeline(const uint32_t* vert, size_t vert_words, const uint32_t* frag, size_t frag_words,
                           VkPolygonMode mode, bool blend) const;
  VkDevice device_;
  VkRenderPass render_pass_;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline fill_ = VK_NULL_HANDLE, wire_ = VK_NULL_HANDLE, segments_ = VK_NULL_HANDLE, markers_ = VK_NULL_HANDLE;
};

}  // namespace gdmr
