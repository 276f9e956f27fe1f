// The ImGui side panel: file, refinement controls, settings (everything the CLI can set), counts and quality,
// the smallest-angle legend and histogram, per-iteration and frame time plots, saving. It only reads the session
// and reports what the user asked for in UiActions; the app carries the actions out between frames.
#pragma once
#include <string>
#include <vector>

#include "io/triangle_writer.h"
#include "mesh_gpu_view.h"
#include "mesh_renderer.h"
#include "session.h"

namespace gdmr {

constexpr float kPanelWidth = 380.0f;  // the panel is docked left; the mesh gets the rest of the window

struct UiState {
  SessionSettings edit;        // what Open and Restart use (the session keeps what it runs with)
  bool running = false;
  DrawToggles draw;
  bool wireframe_available = true;
  std::string open_path;
  std::string save_base, vtu_path, screenshot_path = "gdmr-viewer.png";
  TriangleOutputOptions save;
  std::vector<std::string> assets;  // .poly files bundled with gdmr (GDMR_ASSETS_DIR)
  std::string message;
  bool message_is_error = false;
  int plot_series = 0;
};

struct FrameStats {
  std::vector<float> frame_ms;  // recent frame times, oldest first
  float step_ms = 0, refresh_ms = 0;
  const char* present_mode = "";
};

struct UiActions {
  std::string open;  // non-empty: open this file
  bool step = false, restart = false, fit = false;
  bool save_triangle = false, save_vtu = false, screenshot = false, check = false;
};

void draw_ui(UiState& ui, const Session& s, const MeshDigest& d, const FrameStats& f, const std::string& device,
             UiActions& act);

// The .poly files in `dir`, sorted (empty when it does not exist).
std::vector<std::string> list_assets(const std::string& dir);

}  // namespace gdmr
