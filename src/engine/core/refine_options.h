// What the user asked of the refinement (Triangle's switches map onto these; see docs/CLI.md). In core/ with the
// other input types: the refiner, the backends, the API and the stats writer (io/stats_json.h) all read it.
#pragma once
#include <cstdint>
#include <memory>

#include "rules_math.h"  // GDMR_STAR_SEARCH_ABOVE_DEG

namespace gdmr {

class SizingGrid;  // refine/sizing_field.h

struct RefineOptions {
  bool quality = false;           // -q: bound the smallest angle
  double min_angle_deg = 20.7;    // -q<deg>
  double max_area = -1;           // -a<area>: global bound (<= 0: none)
  bool regional_areas = false;    // -a without a number: per-region bounds from the .poly
  bool concentric_shells = true;  // split at power-of-two distances from small input angles (--no-shells: midpoint)
  double shell_angle_deg = 60;    // segments meeting below this angle get concentric shells / exemption
  // The Steiner point of a poor triangle (core/rules_math.h steiner_point): Üngör's off-centre, as Triangle 1.6
  // (default), or the plain circumcentre (--circumcentres, the seed paper's rule).
  bool off_centres = true;
  // Above GDMR_STAR_SEARCH_ABOVE_DEG (34 degrees, where Triangle's off-centres stop terminating), with off-centres:
  // the point is searched among candidates for the one whose star leaves the fewest poor triangles without
  // shrinking the scale (rules_math.h, "Star search");
  // false (--no-star-search): the off-centre at every bound.
  bool star_search = true;
  // With -q, a subsegment is encroached only by a point inside its diametral lens (Shewchuk's; Triangle's default
  // for quality meshing); false (--diametral-circles, and always with -D): inside its diametral circle.
  bool diametral_lenses = true;
  // With -q and no area bound: poor triangles with the shortest edge go first, and the Steiner points of one
  // iteration are kept two triangles apart (graded() below), which grades the mesh as
  // Triangle's sequential order does; false (--worst-first): the worst triangles first, footprints the cavities.
  bool graded_order = true;
  int no_boundary_steiner = 0;    // -Y: 1 = no Steiner points on boundary segments, 2 (-YY) = on any segment
  int64_t max_steiner = -1;       // -S<n>: cap on inserted points (< 0: none)
  int64_t max_iterations = -1;    // --max-iterations (< 0: none)
  double mean_quality_stop = -1;  // --mean-quality q: stop once the mean quality reaches q (the paper uses 0.8)
  // A sizing field (--size-*): bounds every triangle's area by the field at its centroid, on top of -a.
  std::shared_ptr<const SizingGrid> sizing;
  // --mis device: the independent sets come from the claim passes (refine/mis.h ClaimMis) on the backend's device
  // instead of the host's greedy selection (the paper's method, the default).
  bool device_mis = false;
  // Also run the host's greedy MIS on every candidate set, only to report its size next to the device set's
  // (IterationStats::host_mis_winners; bench_backends --mis-sizes). Not timed as selection.
  bool compare_mis = false;
  // With device_mis on a GPU backend: the GPU-resident loop (issue 6). Whole iterations (classify, claim MIS, slot
  // allocation by a scan, insert, flip rounds) are recorded on the device with indirect dispatches that read their
  // counts from a device state block; the host reads that small block once per batch of `resident_batch`
  // iterations and never sees a candidate. false (--loop passes): the host drives each pass and reads its counts
  // (the candidates still stay on the device). Backends without a resident loop (the serial reference) run the
  // same rule pass by pass: the meshes are the same either way.
  bool resident = true;
  uint32_t resident_batch = 8;  // --batch: iterations recorded per submit in the resident loop (>= 1)
  // Once refinement meets the bounds, remove the Steiner points they do not need (coarsen/coarsen.h): kAuto where
  // the angle bound alone sets the mesh size (-q without -a, regional bounds or a sizing field: graded meshes, where
  // it removes up to half of the triangles, a fifth at the median); kOn (--coarsen) with any bounds; kOff
  // (--no-coarsen).
  enum class Coarsen { kAuto, kOn, kOff };
  Coarsen coarsen = Coarsen::kAuto;
  bool conforming = false;  // -D: every triangle Delaunay (the coarsening keeps it so)

  // Whether the graded order (core/rules_math.h triangle_priority, GDMR_GRADED_RINGS) applies: where the angle
  // bound alone sets the mesh size, -q without -a, regional bounds or a sizing field. Where an area bound is in
  // force the worst triangles go first: area refinement makes the mesh nearly uniform, the meshes are already
  // smaller than Triangle's there, and shortest-first would take hundreds of iterations to sweep the scales.
  bool star_search_on() const {
    return quality && star_search && off_centres && min_angle_deg > GDMR_STAR_SEARCH_ABOVE_DEG;
  }
  bool coarsen_on() const {
    if (!quality || coarsen == Coarsen::kOff) return false;
    return coarsen == Coarsen::kOn || (!(max_area > 0) && !regional_areas && !sizing);
  }
  bool graded() const { return quality && graded_order && !(max_area > 0) && !regional_areas && !sizing; }
};

}  // namespace gdmr
