// The command line of `gdmr`: Triangle's switch syntax (concatenated letters, numbers glued to their letter,
// e.g. -pq30a0.08) plus a few long options for what Triangle has no letter for. docs/CLI.md is the user-facing
// description of every switch; this header only says what each one sets. In the API (not src/cli) so that the
// CLI, the viewer and library callers read a switch string the same way.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/refine_options.h"
#include "triangle_switches.h"

namespace gdmr {

// A mistake on the command line (exit status 2). The message is complete and printed as "gdmr: <message>".
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CliOptions : TriangleSwitches {
  // --- input and output names (Triangle's rules, see resolve_names in cli_options.cpp) ------------------------
  std::string input;         // the file that is read
  bool input_is_node = false;  // read as a point set (.node): no segments, holes or regions
  std::string output_base;   // files are output_base + ".node", ".ele", ...

  // --- Triangle switches: every letter's field comes from TriangleSwitches (api/triangle_switches.h), which
  // parses them for the CLI and Python alike; -C is also --check. --------------------------------------------
  bool strict_segments = false;   // --strict-segments: refuse crossing segments and segments outside the domain
  std::string mesh_base;          // -r (refine_mesh): the input name without .node/.ele/.poly/.area

  // --- long options ----------------------------------------------------------------------------------------
  std::string backend = "auto";
  int device = -1;                // --device N
  bool profile = false;           // --profile
  bool list_devices = false;      // --list-devices
  int64_t gpu_memory_mib = 0;     // --gpu-memory MIB (0: no limit)
  std::string vtu, svg, png, stats;
  std::string msh, msh22;         // --msh FILE (gmsh MSH 4.1), --msh22 FILE (MSH 2.2)
  bool concentric_shells = true;  // --no-shells clears it
  bool off_centres = true;        // --circumcentres clears it
  bool star_search = true;        // --no-star-search clears it
  RefineOptions::Coarsen coarsen = RefineOptions::Coarsen::kAuto;  // --coarsen / --no-coarsen
  bool diametral_lenses = true;   // --diametral-circles clears it (and -D)
  bool graded_order = true;       // --worst-first clears it
  bool device_mis = false;        // --mis device
  bool resident = true;           // --loop resident|passes (with --mis device)
  uint32_t resident_batch = 8;    // --batch N
  double mean_quality = -1;       // --mean-quality
  int64_t max_iterations = -1;    // --max-iterations
  bool partial = false;           // --partial: write the mesh even when refinement stopped before the bounds held
  // Sizing field (refine/sizing_field.h): sources and the gradation bound.
  std::string size_points;        // --size-points FILE.node: first vertex attribute = size there
  std::string size_mesh;          // --size-mesh BASE: BASE.node (first attribute = size) + BASE.ele, a background mesh
  double size_boundary = -1;      // --size-boundary H: size H along the input segments
  double size_max = -1;           // --size-max H: cap (alone: a uniform size)
  double gradation = 0.3;         // --gradation G
  int64_t size_grid = 512;        // --size-grid N: grid nodes along the longer side
  bool sizing() const { return !size_points.empty() || !size_mesh.empty() || size_boundary > 0 || size_max > 0; }

  bool version = false;  // --version (help: -h, --help; notes, printed as warnings unless -Q: TriangleSwitches)

  // Refinement runs for -q, -a, -D (Triangle's rule: all three imply its quality pass) and --mean-quality.
  bool refines() const {
    return quality || max_area > 0 || regional_areas || conforming || mean_quality > 0 || sizing();
  }
};

// The API's strict number conversions (api/triangle_switches.h to_double, to_count: Triangle's strtod would read
// "30.5.5" as 30.5), failing with UsageError; for the CLI's and the viewer's long options.
double number(const std::string& s, const std::string& what);
int64_t count(const std::string& s, const std::string& what);

// Parses the arguments after the program name. Throws UsageError. With --help or --version (or -h) the other
// arguments are still parsed, but no input file is required.
CliOptions parse_command_line(const std::vector<std::string>& args);

// Triangle's output naming: "dir/name" -> "dir/name.1", "dir/name.1" -> "dir/name.2" (the last dot-separated
// part of the file name, when it is all digits, is the mesh's iteration number).
std::string next_iteration_name(const std::string& base);

std::string usage_text();
std::string version_text();

// The Triangle switches of one word, as the command line reads them: "pq30a0.1" (the leading dash optional) sets
// the same fields of a default CliOptions that "-pq30a0.1" does. Throws UsageError. For library callers and the
// Python module (api/mesh_options.h apply_switches), so that a switch string means one thing everywhere.
CliOptions parse_triangle_switches(const std::string& switches);

}  // namespace gdmr
