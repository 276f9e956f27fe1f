#include "window.h"

#include <GLFW/glfw3.h>

#include <cstdio>

#include "gpu_device.h"

namespace gdmr {

namespace {
void on_glfw_error(int code, const char* what) { std::fprintf(stderr, "gdmr-viewer: glfw: %s (%d)\n", what, code); }
}  // namespace

Window::Window(int width, int height, const std::string& title) {
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw EnvironmentError("cannot open a window: no display (is DISPLAY set? try xvfb-run -a)");
  if (!glfwVulkanSupported()) {
    glfwTerminate();
    throw EnvironmentError("GLFW found no Vulkan loader/driver for windows");
  }
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw EnvironmentError("glfwCreateWindow failed");
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetDropCallback(window_, &Window::on_drop);
  glfwSetKeyCallback(window_, &Window::on_key);  // installed before ImGui's, which calls it after its own
}

Window::~Window() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

bool Window::should_close() const { return glfwWindowShouldClose(window_); }

void Window::set_title(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }

std::pair<int, int> Window::framebuffer_size() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return {w, h};
}

void Window::wait_while_minimised() const {
  for (auto [w, h] = framebuffer_size(); (w == 0 || h == 0) && !should_close(); std::tie(w, h) = framebuffer_size())
    glfwWaitEvents();
}

std::vector<std::string> Window::take_drops() { return std::exchange(drops_, {}); }

std::vector<int> Window::take_keys() { return std::exchange(keys_, {}); }

void Window::on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT) static_cast<Window*>(glfwGetWindowUserPointer(w))->keys_.push_back(key);
}

void Window::on_drop(GLFWwindow* w, int count, const char** paths) {
  auto* self = static_cast<Window*>(glfwGetWindowUserPointer(w));
  for (int i = 0; i < count; ++i) self->drops_.emplace_back(paths[i]);
}

}  // namespace gdmr
