#include "app.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "api/cli_options.h"
#include "core/error.h"
#include "gpu_device.h"
#include "imgui_layer.h"
#include "mesh_gpu_view.h"
#include "mesh_layer.h"
#include "mesh_renderer.h"
#include "png_file.h"
#include "session.h"
#include "swapchain.h"
#include "window.h"

#ifndef GDMR_ASSETS_DIR
#define GDMR_ASSETS_DIR "assets"
#endif

namespace gdmr {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The light grey behind the mesh (the PNG check tells it from mesh pixels).
constexpr VkClearColorValue kBackground = {{0.91f, 0.91f, 0.91f, 1.0f}};
// A mesh layer redraw faster than this follows the view at once; slower ones wait until the view has rested
// this long (the blit previews meanwhile).
constexpr double kFastRedrawMs = 40, kSettleMs = 200;

const char* present_mode_name(VkPresentModeKHR m) {
  switch (m) {
    case VK_PRESENT_MODE_FIFO_KHR: return "fifo (vsync)";
    case VK_PRESENT_MODE_MAILBOX_KHR: return "mailbox";
    case VK_PRESENT_MODE_IMMEDIATE_KHR: return "immediate";
    default: return "other";
  }
}

std::string strip_suffix(const std::string& path) {
  for (const char* sfx : {".poly", ".node"})
    if (path.size() > 5 && path.compare(path.size() - 5, 5, sfx) == 0) return path.substr(0, path.size() - 5);
  return path;
}

}  // namespace

App::App(ViewerArgs args) : args_(std::move(args)) {
  window_ = std::make_unique<Window>(args_.width, args_.height, "gdmr-viewer");
  gpu_ = std::make_unique<GpuDevice>(window_->handle(), args_.validation);
  swapchain_ = std::make_unique<Swapchain>(*gpu_, *window_, args_.vsync);
  imgui_ = std::make_unique<ImGuiLayer>(*gpu_, *window_, *swapchain_);
  layer_ = std::make_unique<MeshLayer>(*gpu_, swapchain_->format());
  renderer_ = std::make_unique<MeshRenderer>(*gpu_, layer_->render_pass());
  view_ = std::make_unique<MeshGpuView>(gpu_->context());
  session_ = std::make_unique<Session>(gpu_->context());

  ui_.edit = args_.settings;
  ui_.save = args_.save;
  ui_.running = args_.run;
  ui_.save_base = args_.save_base;
  ui_.vtu_path = args_.vtu_path;
  ui_.wireframe_available = renderer_->has_wireframe();
  ui_.assets = list_assets(GDMR_ASSETS_DIR);
  stats_.present_mode = present_mode_name(swapchain_->present_mode());
  std::string notes;
  for (const std::string& n : args_.notes) notes += (notes.empty() ? "" : "\n") + n;
  if (!notes.empty()) say(notes, false);
}

App::~App() {
  if (gpu_) vkDeviceWaitIdle(gpu_->device());
}

void App::say(const std::string& text, bool error) {
  ui_.message = text;
  ui_.message_is_error = error;
  if (error || screenshot_mode()) std::fprintf(stderr, "gdmr-viewer: %s\n", text.c_str());
}

PixelRect App::mesh_view() const {
  const VkExtent2D e = swapchain_->extent();
  float scale = 1;
  if (ImGui::GetCurrentContext()) scale = ImGui::GetIO().DisplayFramebufferScale.x;
  const double left = args_.hide_ui ? 0.0 : std::min<double>(kPanelWidth * scale, e.width - 1.0);
  return PixelRect{left, 0, std::max(1.0, e.width - left), std::max(1.0, double(e.height))};
}

void App::fit() {
  const WorldBounds b = session_->bounds();
  camera_.fit(WorldBox{b.x0, b.y0, b.x1, b.y1}, mesh_view());
}

void App::open(const std::string& path) {
  swapchain_->wait_frames();  // the old session's buffers may be in use by frames in flight
  try {
    session_->open(path, ui_.edit);
  } catch (const std::exception& e) {
    if (screenshot_mode()) throw;
    say(e.what(), true);
    view_->refresh(*session_);
    layer_dirty_ = true;
    return;
  }
  view_->refresh(*session_);
  layer_dirty_ = true;
  ui_.open_path = path;
  if (path != args_.input || ui_.save_base.empty()) ui_.save_base = next_iteration_name(strip_suffix(path));
  if (path != args_.input || ui_.vtu_path.empty()) ui_.vtu_path = strip_suffix(path) + ".vtu";
  fit_pending_ = true;
  window_->set_title("gdmr-viewer - " + path);
  say("opened " + path + ": " + std::to_string(session_->num_triangles()) + " triangles after triangulation (" +
          std::to_string(static_cast<int>(1000 * session_->triangulate_seconds())) + " ms)",
      false);
}

void App::restart() {
  swapchain_->wait_frames();
  try {
    session_->restart(ui_.edit);
  } catch (const std::exception& e) {
    if (screenshot_mode()) throw;
    say(e.what(), true);
  }
  view_->refresh(*session_);
  layer_dirty_ = true;
}

void App::refine_step() {
  // A step may grow (reallocate) the engine's buffers and rewrites the viewer's: nothing in flight may use them.
  swapchain_->wait_frames();
  try {
    session_->step();
  } catch (const std::exception& e) {
    if (screenshot_mode()) throw;
    ui_.running = false;
    say(std::string("refinement failed: ") + e.what(), true);
  }
  view_->refresh(*session_);
  layer_dirty_ = true;
  if (session_->last_step_inserted()) {  // the final step only takes the census that ends refinement
    stats_.step_ms = static_cast<float>(1000 * session_->last_step_seconds());
    stats_.refresh_ms = static_cast<float>(1000 * view_->digest().seconds);
    step_log_.push_back(stats_.step_ms);
    refresh_log_.push_back(stats_.refresh_ms);
  }
  if (session_->done()) ui_.running = false;
}

void App::apply(const UiActions& act) {
  if (!act.open.empty()) open(act.open);
  if (act.restart) restart();
  if (act.fit) fit_pending_ = true;
  if (act.screenshot) capture_pending_ = true;
  try {
    if (act.save_triangle && session_->loaded()) {
      swapchain_->wait_frames();
      std::string files;
      for (const std::string& f : session_->save_triangle(ui_.save_base, ui_.save)) files += " " + f;
      say("wrote" + files, false);
    }
    if (act.check && session_->loaded()) {
      swapchain_->wait_frames();
      bool ok = false;
      const std::string verdict = session_->check(ok);
      say(verdict, !ok);
    }
    if (act.save_vtu && session_->loaded()) {
      swapchain_->wait_frames();
      session_->save_vtu(ui_.vtu_path);
      say("wrote " + ui_.vtu_path, false);
    }
  } catch (const std::exception& e) {
    say(e.what(), true);
  }
}

void App::handle_mouse_and_keys(UiActions& act) {
  const ImGuiIO& io = ImGui::GetIO();
  if (!io.WantCaptureMouse) {
    const double sx = io.DisplayFramebufferScale.x, sy = io.DisplayFramebufferScale.y;
    const double mx = io.MousePos.x * sx, my = io.MousePos.y * sy;
    if (io.MouseWheel != 0.0f) camera_.zoom_at(mx, my, std::pow(1.2, io.MouseWheel));
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f) || ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f) ||
        ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f))
      camera_.pan(io.MouseDelta.x * sx, io.MouseDelta.y * sy);
  }
  const std::vector<int> keys = window_->take_keys();
  if (io.WantCaptureKeyboard) return;  // typing into a text field
  for (int key : keys) {
    switch (key) {
      case GLFW_KEY_SPACE:
        if (session_->loaded() && !session_->done()) ui_.running = !ui_.running;
        break;
      case GLFW_KEY_N:
      case GLFW_KEY_RIGHT: act.step = true; break;
      case GLFW_KEY_R: act.restart = true; break;
      case GLFW_KEY_F: act.fit = true; break;
      case GLFW_KEY_W:
        if (ui_.wireframe_available) ui_.draw.wireframe = !ui_.draw.wireframe;
        break;
      default: break;
    }
  }
}

int App::run() {
  if (!args_.input.empty()) open(args_.input);
  int64_t steps_left = screenshot_mode() ? args_.iterations : 0;
  int frames_after = args_.frames_after;
  auto last_frame = Clock::now();
  while (!window_->should_close()) {
    glfwPollEvents();
    for (const std::string& path : window_->take_drops()) open(path);

    imgui_->new_frame();
    UiActions act;
    if (!args_.hide_ui) draw_ui(ui_, *session_, view_->digest(), stats_, gpu_->name(), act);
    handle_mouse_and_keys(act);
    apply(act);

    // At most one refinement step per frame.
    bool stepped = false;
    const bool want = ui_.running || act.step || steps_left > 0;
    if (want && session_->loaded() && !session_->done()) {
      refine_step();
      stepped = true;
      if (steps_left > 0) --steps_left;
    }
    if (steps_left > 0 && (!session_->loaded() || session_->done())) steps_left = 0;  // refinement ended early

    camera_.set_view(mesh_view());
    if (fit_pending_) {
      fit();
      fit_pending_ = false;
    }

    // Redraw the mesh layer when its picture is out of date. A view change alone is previewed by scaling the old
    // picture while redraws are slow (big meshes on a software rasteriser) and the view is still moving.
    const VkExtent2D e = swapchain_->extent();
    if (!(camera_ == last_camera_)) last_camera_move_ = Clock::now();
    last_camera_ = camera_;
    bool redraw = args_.redraw_always || layer_dirty_ || !layer_->valid() || !layer_->has_size(e) || !(ui_.draw == layer_toggles_);
    if (!redraw && !layer_->matches(camera_))
      redraw = last_redraw_ms_ < kFastRedrawMs || ms_since(last_camera_move_) > kSettleMs;
    if (!layer_->has_size(e)) {
      swapchain_->wait_frames();  // the old image may still be read by a frame in flight
      layer_->resize(e);
    }

    VkCommandBuffer cmd = swapchain_->begin_frame(kBackground);
    if (cmd == VK_NULL_HANDLE) {  // swapchain rebuilt (resize): draw next time round
      imgui_->skip();
      fit_pending_ = fit_pending_ || screenshot_mode();
      continue;
    }
    if (redraw) {
      renderer_->prepare(cmd);
      layer_->redraw(cmd, *renderer_, view_->source(), camera_, ui_.draw, kBackground);
      layer_dirty_ = false;
      layer_toggles_ = ui_.draw;
    }
    layer_->composite(cmd, swapchain_->image(), camera_);
    swapchain_->begin_render_pass();
    imgui_->render(cmd);
    swapchain_->end_render_pass();
    bool shoot = false;
    if (screenshot_mode() && steps_left == 0) {
      if (frames_after > 0)
        --frames_after;
      else
        shoot = true;
    }
    if (shoot || capture_pending_) swapchain_->capture_this_frame();
    swapchain_->end_frame();

    const float ms = static_cast<float>(ms_since(last_frame));
    last_frame = Clock::now();
    if (redraw) last_redraw_ms_ = ms;
    frame_log_.push_back({ms, stepped, redraw});
    stats_.frame_ms.push_back(ms);
    if (stats_.frame_ms.size() > 240) stats_.frame_ms.erase(stats_.frame_ms.begin());

    Picture pic;
    const bool got = swapchain_->take_picture(pic);
    if (shoot || capture_pending_) {
      const std::string path = shoot ? args_.screenshot : ui_.screenshot_path;
      capture_pending_ = false;
      if (!got) {
        say("this surface cannot be read back (no TRANSFER_SRC usage): no screenshot", true);
        if (shoot) return 4;
      } else {
        try {
          write_picture_png(path, pic);
          say("wrote " + path + " (" + std::to_string(pic.width) + "x" + std::to_string(pic.height) + ")", false);
        } catch (const std::exception& ex) {
          if (shoot) throw;
          say(ex.what(), true);
        }
      }
      if (shoot) {
        if (args_.frame_times) print_frame_times();
        if (session_->loaded())
          std::printf("gdmr-viewer: %s: %u iterations, %u triangles, %u vertices, worst angle %.2f deg -> %s\n",
                      session_->path().c_str(), session_->report().iterations, session_->num_triangles(),
                      session_->num_vertices(), view_->digest().min_angle_deg, path.c_str());
        if (args_.check && session_->loaded()) {
          bool ok = false;
          const std::string verdict = session_->check(ok);
          std::printf("gdmr-viewer: %s\n", verdict.c_str());
          if (!ok) return 3;
        }
        return gpu_->validation_messages() ? 4 : 0;
      }
    }
  }
  if (args_.frame_times) print_frame_times();
  return 0;
}

void App::print_frame_times() const {
  // Frames with a refinement step are dominated by the step; redrawn frames show what drawing the mesh costs;
  // the rest only blit the cached mesh picture and draw the UI.
  std::vector<float> blit_only, redrawn, with_step;
  for (size_t i = 1; i < frame_log_.size(); ++i) {  // the first frame includes start-up
    const FrameRecord& f = frame_log_[i];
    (f.stepped ? with_step : f.redrawn ? redrawn : blit_only).push_back(f.ms);
  }
  auto report = [](const char* what, std::vector<float> v) {
    if (v.empty()) return;
    std::sort(v.begin(), v.end());
    double sum = 0;
    for (float x : v) sum += x;
    std::printf("gdmr-viewer: %s: %zu times, mean %.2f ms, median %.2f ms, p95 %.2f ms\n", what, v.size(),
                sum / v.size(), v[v.size() / 2], v[std::min(v.size() - 1, v.size() * 95 / 100)]);
  };
  report("frames reusing the mesh picture", blit_only);
  report("frames redrawing the mesh, no step", redrawn);
  report("frames with a step (step + digest + redraw)", with_step);
  report("steps (refinement only)", step_log_);
  report("digests after the steps (GPU digest, readback, markers; cpu: + upload)", refresh_log_);
  std::printf("gdmr-viewer: %u triangles drawn, present mode %s, device %s\n", session_->num_triangles(),
              stats_.present_mode, gpu_->name().c_str());
}

}  // namespace gdmr
