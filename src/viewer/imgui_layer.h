// Dear ImGui on the viewer's device: the GLFW platform backend (mouse, keyboard; it chains any callbacks already
// installed) and the Vulkan renderer backend drawing into the swapchain's render pass, after the mesh.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>

namespace gdmr {

class GpuDevice;
class Swapchain;
class Window;

class ImGuiLayer {
 public:
  ImGuiLayer(GpuDevice& gpu, Window& window, Swapchain& swapchain);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  void new_frame();
  // Ends the ImGui frame and records its draw lists (inside the render pass).
  void render(VkCommandBuffer cmd);
  // Ends the frame without drawing (a frame skipped because the swapchain was rebuilt).
  void skip();

 private:
  GpuDevice& gpu_;
  Swapchain& swapchain_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  uint32_t generation_ = 0;
};

}  // namespace gdmr
