#include "viewer_args.h"

#include "api/cli_options.h"
#include "api/mesh_options.h"

namespace gdmr {

ViewerArgs parse_viewer_args(const std::vector<std::string>& args) {
  ViewerArgs v;
  std::vector<std::string> cli;  // what is left for the CLI's parser
  bool has_input = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](const std::string& name) -> std::string {
      if (const size_t eq = a.find('='); eq != std::string::npos) return a.substr(eq + 1);
      if (i + 1 >= args.size()) throw UsageError(name + " needs a value");
      return args[++i];
    };
    auto is = [&](const char* name) { return a == name || a.rfind(std::string(name) + "=", 0) == 0; };
    if (is("--screenshot")) {
      v.screenshot = value("--screenshot");
    } else if (is("--iterations")) {
      v.iterations = count(value("--iterations"), "--iterations");
    } else if (is("--frames-after")) {
      v.frames_after = static_cast<int>(count(value("--frames-after"), "--frames-after"));
    } else if (is("--size")) {
      const std::string s = value("--size");
      const size_t x = s.find('x');
      if (x == std::string::npos) throw UsageError("--size " + s + ": expected WIDTHxHEIGHT, e.g. 1280x800");
      v.width = static_cast<int>(count(s.substr(0, x), "--size width"));
      v.height = static_cast<int>(count(s.substr(x + 1), "--size height"));
      if (v.width < 64 || v.height < 64) throw UsageError("--size " + s + ": at least 64x64");
    } else if (a == "--run") {
      v.run = true;
    } else if (a == "--no-vsync") {
      v.vsync = false;
    } else if (a == "--validation") {
      v.validation = true;
    } else if (a == "--hide-ui") {
      v.hide_ui = true;
    } else if (a == "--frame-times") {
      v.frame_times = true;
    } else if (a == "--redraw-always") {
      v.redraw_always = true;
    } else {
      if (!a.empty() && a[0] != '-') has_input = true;
      // Options of the CLI that take a value: keep the value with them.
      for (const char* opt : {"--backend", "--output", "--vtu", "--svg", "--png", "--stats", "--mean-quality",
                              "--max-iterations"})
        if (a == opt && i + 1 < args.size()) {
          cli.push_back(a);
          ++i;
          break;
        }
      cli.push_back(args[i]);
    }
  }
  // The CLI's parser insists on an input file; the viewer may start without one (a placeholder name stands in).
  if (!has_input) cli.push_back("untitled.poly");
  const CliOptions o = parse_command_line(cli);
  v.help = o.help;
  v.version = o.version;
  if (v.help || v.version) return v;
  if (has_input) {
    v.input = o.input;
    v.save_base = o.output_base;
  }

  // The same translation of the switches as the CLI's and the library's (api/mesh_options.h). The sizing field
  // (--size-*) is built over an initial mesh by the pipeline; the viewer's Session does not build one.
  const MeshOptions mo = mesh_options_from(o);
  RefineOptions& r = v.settings.refine;
  r = refine_options(mo);
  // The CLI only triangulates unless asked to refine; the viewer exists to watch refinement, so with no bound
  // given it refines to Ruppert's guaranteed 20.7 degrees.
  if (!o.refines()) r.quality = true;
  v.settings.triangulate = triangulate_options(mo);
  if (o.backend == "cpu")
    v.settings.backend = BackendChoice::kCpu;
  else if (o.backend == "vulkan" || o.backend == "auto")
    v.settings.backend = BackendChoice::kVulkan;
  else
    throw UsageError("backend " + o.backend + " is not available in the viewer (use vulkan or cpu)");

  v.save.zero_based = o.zero_based;
  v.save.write_node = !o.no_node;
  v.save.write_ele = !o.no_ele;
  v.save.write_poly = (o.pslg || o.convex_hull) && !o.no_poly;
  v.save.write_edges = o.edges;
  v.save.write_neigh = o.neighbours;
  v.save.region_attributes = o.region_attributes && o.pslg;
  v.vtu_path = o.vtu;
  v.notes = o.notes;
  v.check = o.check;
  if (!o.svg.empty() || !o.png.empty() || !o.stats.empty())
    v.notes.push_back("--svg, --png and --stats are the CLI's; the viewer ignores them (save from the UI)");
  if (!v.screenshot.empty() && v.input.empty()) throw UsageError("--screenshot needs an input file");
  return v;
}

std::string viewer_usage_text() {
  return R"(gdmr-viewer: watch Delaunay refinement run on the GPU, one iteration per frame.

usage: gdmr-viewer [viewer options] [gdmr switches] [input.poly | input.node]

Viewer options:
  --screenshot FILE   open a window, run --iterations steps (one per frame), draw --frames-after more frames,
                      save the window as a PNG and exit (works under xvfb-run)
  --iterations N      steps before the screenshot (default 0: the initial triangulation)
  --frames-after N    frames drawn after the last step before the screenshot (default 3)
  --run               start refining at once (interactive mode)
  --size WxH          window size (default 1280x800)
  --no-vsync          present without waiting for vertical sync (frame timing)
  --hide-ui           draw the mesh only
  --frame-times       print frame time statistics at exit
  --redraw-always     redraw the mesh every frame, as while panning (for timing; normally an unchanged
                      picture is reused)
  --validation        enable the Khronos validation layer
gdmr switches (see gdmr -h and docs/CLI.md): -q[deg] -a[area] -D -c -Y -S[n] -z -e -n -A, --backend vulkan|cpu,
  --no-shells, --circumcentres, --diametral-circles, --worst-first, --mean-quality Q, --max-iterations N, --output BASE (save name), --vtu FILE (save name).
  Without -q, -a, -D or --mean-quality the viewer refines with -q (20.7 degrees).
Mouse: drag to pan, wheel to zoom toward the cursor. Keys: space run/pause, N step, R restart, F fit, W wireframe.
  -C/--check checks the mesh after a --screenshot (also a button in the Save panel).
Exit status: 0 done, 1 bad input file, 2 bad command line, 3 --check failed, 4 other error,
  5 no display or no usable Vulkan device.
)";
}

}  // namespace gdmr
