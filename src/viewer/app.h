// gdmr-viewer's frame loop and how its pieces fit:
//
//   Window (GLFW) ── GpuDevice: ONE VkDevice that presents and computes; the engine adopts it (VkContext::adopt)
//        │                      and make_vulkan_backend runs on it
//   Swapchain (render pass, 2 frames in flight, screenshot readback) ── ImGuiLayer (ImGui on the same device)
//   Session (read, triangulate, Refiner) ─ step() ─► MeshGpuView.refresh(): digest on the GPU, markers
//        │                                                   │ device addresses
//   UiPanels (ImGui) ─► UiActions ─► App                MeshRenderer: triangles / segments / markers drawn straight
//   Camera (pan, zoom toward cursor, fit)                   from the engine's buffers into the MeshLayer image
//
// Each frame: poll input, build the UI, carry out what it asked for, run AT MOST ONE refinement step (after
// waiting for the frames in flight, since a step may reallocate the buffers they draw from), redraw the mesh layer
// if the mesh, the view or the toggles changed, blit it into the swapchain image, draw the UI over it and present.
// A step blocks its frame, but the UI keeps drawing between steps, and frames that change nothing in the mesh
// picture cost a blit rather than millions of triangles.
#pragma once
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "camera.h"
#include "ui_panels.h"
#include "viewer_args.h"

namespace gdmr {

class GpuDevice;
class ImGuiLayer;
class MeshGpuView;
class MeshLayer;
class MeshRenderer;
class Session;
class Swapchain;
class Window;

class App {
 public:
  // Throws EnvironmentError when there is no display or usable device.
  explicit App(ViewerArgs args);
  ~App();
  // Returns the exit status. In --screenshot mode, errors propagate (input errors as InputError).
  int run();

 private:
  bool screenshot_mode() const { return !args_.screenshot.empty(); }
  void open(const std::string& path);
  void restart();
  void refine_step();
  void apply(const UiActions& act);
  void handle_mouse_and_keys(UiActions& act);
  PixelRect mesh_view() const;
  void fit();
  void say(const std::string& text, bool error);
  void print_frame_times() const;

  ViewerArgs args_;
  // Declared in construction order; destroyed in reverse (session buffers before the device).
  std::unique_ptr<Window> window_;
  std::unique_ptr<GpuDevice> gpu_;
  std::unique_ptr<Swapchain> swapchain_;
  std::unique_ptr<ImGuiLayer> imgui_;
  std::unique_ptr<MeshLayer> layer_;
  std::unique_ptr<MeshRenderer> renderer_;
  std::unique_ptr<MeshGpuView> view_;
  std::unique_ptr<Session> session_;

  Camera camera_;
  UiState ui_;
  FrameStats stats_;
  bool fit_pending_ = false;
  bool layer_dirty_ = true;       // the mesh changed since the layer was drawn
  DrawToggles layer_toggles_;     // what the layer was drawn with
  Camera last_camera_;            // the previous frame's view
  std::chrono::steady_clock::time_point last_camera_move_{};
  double last_redraw_ms_ = 0;     // wall time of the last frame that redrew the layer
  bool capture_pending_ = false;  // the UI asked for a screenshot
  struct FrameRecord {
    float ms;
    bool stepped, redrawn;
  };
  std::vector<FrameRecord> frame_log_;  // every frame, for --frame-times
  std::vector<float> step_log_;         // every step's wall time (ms)
  std::vector<float> refresh_log_;      // the digest + marker upload after each step (ms)
};

}  // namespace gdmr
