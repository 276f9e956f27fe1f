// What a library user asks of a meshing run: the CLI's switches as plain fields (docs/CLI.md describes each one by
// its switch, named in the comments), translated onto the engine's own option structs in one place.
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "backend_select.h"
#include "../core/refine_options.h"
#include "../triangulate/initial_triangulation.h"

namespace gdmr {

// A request that cannot be met: an option out of range, an unknown or unavailable backend. The message is the
// CLI's wording for the same mistake (the CLI reports it as a usage error, exit 2).
class OptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct CliOptions;  // api/cli_options.h

// A sizing field (refine/sizing_field.h): target edge lengths from point sources, a background mesh, the input's
// segments or a cap, graded so neighbouring sizes differ by at most `gradation`. Any source turns refinement on.
struct SizingOptions {
  std::string points;      // a .node whose first vertex attribute is the size there (--size-points)
  std::string mesh;        // BASE: BASE.node (first attribute = size) + BASE.ele, a background mesh (--size-mesh)
  double boundary = -1;    // > 0: this size along the input segments (--size-boundary)
  double max = -1;         // > 0: a cap on the size; alone a uniform size (--size-max)
  double gradation = 0.3;  // (--gradation)
  int64_t grid = 512;      // grid nodes along the domain's longer side (--size-grid)
  bool any() const { return !points.empty() || !mesh.empty() || boundary > 0 || max > 0; }
};

struct MeshOptions {
  // --- bounds ------------------------------------------------------------------------------------------------
  double min_angle_deg = -1;      // >= 0 (below 60): no angle below this (-q<deg>; Ruppert guarantees 20.7); < 0: none
  double max_area = -1;           // > 0: no triangle larger than this (-a<area>); <= 0: none
  bool regional_areas = false;    // each region's own max_area bounds its triangles (-a alone)
  // --- initial triangulation ---------------------------------------------------------------------------------
  bool conforming = false;        // conforming Delaunay: every edge Delaunay, segments split as needed (-D)
  bool convex_hull = false;       // mesh the convex hull, concavities included (-c)
  // Refuse crossing segments and segments outside the domain instead of splitting / dropping them with a warning
  // as Triangle does (--strict-segments).
  bool strict_segments = false;
  bool ignore_holes = false;      // the input's holes are not carved (-O)
  // --- refinement rules --------------------------------------------------------------------------------------
  bool concentric_shells = true;  // false: split segments at midpoints only (--no-shells)
  bool off_centres = true;        // false: plain circumcentres of poor triangles (--circumcentres)
  bool star_search = true;        // false: no star search above 34 degrees (--no-star-search)
  RefineOptions::Coarsen coarsen = RefineOptions::Coarsen::kAuto;  // (--coarsen, --no-coarsen; coarsen/coarsen.h)
  bool diametral_lenses = true;   // false: encroachment by diametral circles (--diametral-circles; always with -D)
  bool graded_order = true;       // false: worst triangles first even without an area bound (--worst-first)
  int no_steiner_on_segments = 0; // 1: none on boundary segments (-Y); 2: none on any segment (-YY)
  int64_t max_steiner = -1;       // >= 0: at most this many Steiner points (-S<n>)
  int64_t max_iterations = -1;    // >= 0: at most this many iterations (--max-iterations)
  double mean_quality = -1;       // in (0, 1]: stop once the mean quality reaches it (--mean-quality)
  SizingOptions sizing;           // (--size-*)
  // --- where it runs -----------------------------------------------------------------------------------------
  std::string backend = "auto";   // cpu | vulkan | cuda | auto (--backend)
  int device = -1;                // GPU index (--device); -1: the best one
  uint64_t gpu_memory_budget = 0; // bytes of device memory the Vulkan backend may hold (--gpu-memory); 0: no limit
  bool profile = false;           // GPU time per pass (--profile; see backend_profile_text)
  bool device_mis = false;        // the independent set chosen on the GPU (--mis device)
  bool resident = true;           // with device_mis: whole iterations recorded on the GPU (--loop resident|passes)
  uint32_t resident_batch = 8;    // iterations per submit in the resident loop (--batch)

  // Refinement runs when an angle or area bound, -D, a mean-quality stop or a sizing field is asked for (the CLI's
  // rule); otherwise the result is the initial triangulation.
  bool refines() const {
    return min_angle_deg >= 0 || max_area > 0 || regional_areas || conforming || mean_quality > 0 || sizing.any();
  }
};

// Throws OptionError for a value out of range (the CLI's checks: angle in [0, 60), mean quality in (0, 1],
// -Y level 0..2, a known backend name).
void validate_options(const MeshOptions& o);
// Options that are valid but worth a word (a minimum angle above about 37 degrees), as the library's warnings.
std::vector<std::string> option_warnings(const MeshOptions& o);

// A Triangle switch string ("pq30a0.1", the dash optional; api/cli_options.h reads it, as the CLI does) onto `o`:
// the switches given set their fields (-q[deg] min_angle_deg, -a[area] max_area or regional_areas, -D, -c, -Y/-YY,
// -S[n]) and leave the others as they are. Switches about files and messages (-p -z -e -n -N -E -P -A -C -Q -V)
// mean nothing to a library call and are ignored; -r and any other mistake throw OptionError with the CLI's message.
void apply_switches(const std::string& switches, MeshOptions& o);

// The gdmr program's command line (and the viewer's, which reads the same switches) as MeshOptions: the one
// translation of its switches onto a meshing request. Switches about files, messages and checking stay in the
// CliOptions; the input itself is named by it too (-r: an existing mesh; see MeshSource in api/pipeline.h).
MeshOptions mesh_options_from(const CliOptions& c);

// The engine's views of the same request: the only translation onto RefineOptions, for every front end. The
// sizing field is not among them (it is built over the initial mesh: Pipeline::build_sizing).
RefineOptions refine_options(const MeshOptions& o);
TriangulateOptions triangulate_options(const MeshOptions& o);
BackendRequest backend_request(const MeshOptions& o);

}  // namespace gdmr
