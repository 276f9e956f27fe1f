// The viewer's command line: its own options (window, screenshot mode) plus every switch of the gdmr CLI, parsed by
// the CLI's own parser (api/cli_options.h, in the library) so both programs read `-pq30a0.1 --backend cpu` the same way.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/triangle_writer.h"
#include "session.h"

namespace gdmr {

struct ViewerArgs {
  std::string input;              // empty: start with no file (open one from the UI)
  SessionSettings settings;       // from the CLI switches
  TriangleOutputOptions save;     // -z -e -n -A -N -E -P: what "Save Triangle files" writes
  std::string save_base;          // --output, else the CLI's naming (input.1)
  std::string vtu_path;           // --vtu
  std::vector<std::string> notes; // switches the viewer accepts but does not act on, to be shown
  bool check = false;             // -C/--check: in screenshot mode, check the mesh after the shot (exit 3 if bad)

  // Viewer options.
  std::string screenshot;         // --screenshot FILE: headless run, then save the window as PNG and exit
  int64_t iterations = 0;         // --iterations N: refinement steps (one per frame) before the screenshot
  int frames_after = 3;           // --frames-after N: frames drawn after the last step, before the screenshot
  bool run = false;               // --run: start refining right away (interactive mode)
  int width = 1280, height = 800; // --size WxH
  bool vsync = true;              // --no-vsync: present as fast as possible (frame timing)
  bool validation = false;        // --validation: Khronos validation layer
  bool hide_ui = false;           // --hide-ui: mesh only
  bool frame_times = false;       // --frame-times: print frame time statistics at exit
  bool redraw_always = false;     // --redraw-always: redraw the mesh every frame (what a moving view costs)
  bool help = false, version = false;
};

// Throws UsageError (api/cli_options.h).
ViewerArgs parse_viewer_args(const std::vector<std::string>& args);
std::string viewer_usage_text();

}  // namespace gdmr
