// The GLFW window: creation without an OpenGL context (Vulkan draws into it), files dropped onto it, key presses
// (queued, so a tap shorter than a frame is not lost) and its framebuffer size. Mouse input goes through Dear
// ImGui's GLFW backend (imgui_layer.h), which chains to the callbacks installed here and tells the app whether the
// UI wants the mouse or keyboard.
#pragma once
#include <string>
#include <utility>
#include <vector>

struct GLFWwindow;

namespace gdmr {

class Window {
 public:
  // Throws EnvironmentError (gpu_device.h) without a display or without Vulkan support in GLFW.
  Window(int width, int height, const std::string& title);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  bool should_close() const;
  void set_title(const std::string& title);
  // Framebuffer size in pixels (what the swapchain must match); (0, 0) while minimised.
  std::pair<int, int> framebuffer_size() const;
  // Blocks until the window has a non-zero framebuffer again (minimised windows have no swapchain).
  void wait_while_minimised() const;
  // Paths dropped onto the window since the last call.
  std::vector<std::string> take_drops();
  // GLFW_KEY_* codes pressed (or auto-repeated) since the last call.
  std::vector<int> take_keys();

 private:
  static void on_drop(GLFWwindow* w, int count, const char** paths);
  static void on_key(GLFWwindow* w, int key, int scancode, int action, int mods);
  GLFWwindow* window_ = nullptr;
  std::vector<std::string> drops_;
  std::vector<int> keys_;
};

}  // namespace gdmr
