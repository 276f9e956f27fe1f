// Notices refinement that will not end: a bound no point rule can reach (angle bounds beyond about 34-35
// degrees on some inputs), or segment splitting that feeds itself. Without it such a run grows until memory or
// the Steiner cap runs out; with it, it stops with StopReason::kNotConverging, a message that says what was seen,
// and the mesh so far (the CLI writes it only with --partial, exit 6). The rule, stated in docs/CLI.md:
//
//  * Quality: over iterations in which no poor triangle is too large (the growth is not the area bounds' doing),
//    the mesh has grown kGrowth-fold, and by at least kFloor triangles, since the poor triangles were fewest,
//    and they have not become fewer since. Converging runs shed poor triangles as they grow; runs that do not
//    converge keep making them as fast as they fix them.
//  * Segments: a run of consecutive segment-phase iterations (no triangle phase in between) has grown the mesh
//    kSegmentGrowth-fold and by at least kFloor triangles: encroached subsegments that keep producing new ones.
//
// kFloor keeps small meshes (graded refinement from a tiny feature grows many-fold while its poor count rises)
// from ever tripping it; it costs a non-converging run at most max(kGrowth x, kFloor +) its best size.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

namespace gdmr {

class ConvergenceWatch {
 public:
  static constexpr uint64_t kGrowth = 16;
  static constexpr uint64_t kSegmentGrowth = 64;
  static constexpr uint64_t kFloor = 65536;

  explicit ConvergenceWatch(uint64_t initial_triangles) : last_triangles_(initial_triangles) {}

  // Feeds one completed iteration: whether it split subsegments, its census of the mesh it classified (poor, and
  // of them too large) and the triangles after it. Returns the stop message once the run is seen not to converge.
  struct Iteration {
    bool segment_phase;
    uint64_t poor, poor_area, triangles;
  };
  std::optional<std::string> observe(const Iteration& it) {
    if (it.segment_phase) {
      if (!in_segment_run_) segment_run_start_ = last_triangles_;
      in_segment_run_ = true;
    } else {
      in_segment_run_ = false;
      if (it.poor_area > 0) {
        have_best_ = false;  // area refinement under way: its growth says nothing about convergence
      } else if (!have_best_ || it.poor < best_poor_) {
        have_best_ = true;
        best_poor_ = it.poor;
        best_triangles_ = last_triangles_;
      }
    }
    last_triangles_ = it.triangles;
    const uint64_t t = it.triangles;
    if (in_segment_run_ && grew(segment_run_start_, t, kSegmentGrowth))
      return "not converging: " + std::to_string(t) + " triangles after consecutive segment splits grew the mesh " +
             std::to_string(t / segment_run_start_) + "-fold (encroached subsegments keep producing new ones; " +
             "input angles far below 1 degree or features below floating-point resolution?)";
    if (have_best_ && best_poor_ > 0 && grew(best_triangles_, t, kGrowth))
      return "not converging: the mesh grew from " + std::to_string(best_triangles_) + " to " + std::to_string(t) +
             " triangles while the poor triangles never fell below " + std::to_string(best_poor_) +
             " (the angle bound is likely beyond what this input allows)";
    return std::nullopt;
  }

 private:
  static bool grew(uint64_t from, uint64_t to, uint64_t factor) {
    return from > 0 && to >= factor * from && to - from >= kFloor;
  }

  uint64_t last_triangles_ = 0;
  bool in_segment_run_ = false;
  uint64_t segment_run_start_ = 0;
  bool have_best_ = false;
  uint64_t best_poor_ = 0, best_triangles_ = 0;
};

}  // namespace gdmr
