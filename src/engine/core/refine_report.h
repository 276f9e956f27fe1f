// What a refinement run reports (refine/driver.h's Refiner fills it): why it stopped, the censuses, counts, phase
// timings and the per-iteration trace. Plain data in core/ so that the writers (io/stats_json.h), the API and the
// front ends read it without depending on the refiner.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace gdmr {

// What classify-triangles saw, for stop tests and progress lines.
struct TriangleCensus {
  uint64_t triangles = 0;
  uint64_t poor = 0;          // poor and not exempt
  uint64_t poor_area = 0;     // of them, those over an area bound (the rest are poor by their angle alone)
  uint64_t exempt = 0;        // skinny next to a small input angle: left alone on purpose
  uint64_t rejected = 0;      // Steiner points that encroached a subsegment (turned into segment splits)
  double mean_quality = 0;    // mean of TriangleShape::quality over all triangles
  double worst_ratio = 0;     // largest radius-edge ratio among non-exempt triangles
};

// Why refinement stopped. kResourceLimit: a backend pass hit a resource limit (the --gpu-memory budget, device
// memory, the 2^30 triangles an edge reference can address); the mesh is that of the last completed iteration, and
// RefineReport::stop_message says which limit.
// kNotConverging: refine/convergence_watch.h saw the mesh grow without the poor triangles becoming fewer.
enum class StopReason { kConverged, kMeanQuality, kSteinerCap, kIterationCap, kAborted, kResourceLimit, kNotConverging };
inline const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::kConverged: return "converged";
    case StopReason::kMeanQuality: return "mean-quality";
    case StopReason::kSteinerCap: return "steiner-cap";
    case StopReason::kIterationCap: return "iteration-cap";
    case StopReason::kAborted: return "aborted";
    case StopReason::kResourceLimit: return "resource-limit";
    case StopReason::kNotConverging: return "not-converging";
  }
  return "unknown";
}

struct IterationStats {
  uint32_t iteration = 0;
  bool segment_phase = false;  // this iteration split encroached subsegments (else: poor triangles)
  uint64_t candidates = 0, winners = 0, flips = 0;
  uint64_t host_mis_winners = 0;  // with RefineOptions::compare_mis: the host greedy MIS's size on the same set
  uint64_t triangles = 0, poor = 0;
  uint64_t poor_area = 0;  // of the poor triangles, those over an area bound
  double worst_ratio = 0;
  double seconds_classify = 0, seconds_select = 0, seconds_insert = 0, seconds_flip = 0;
  // The GPU-resident loop runs whole iterations on the device: its batch's wall time, shared evenly among the
  // batch's iterations, is here instead of in the four phases above (--profile gives the GPU time per pass).
  double seconds_resident = 0;
  bool resident = false;  // this iteration ran in the GPU-resident loop
};

// What the coarsening (coarsen/coarsen.h) did after refinement met the bounds.
struct CoarsenReport {
  bool ran = false;
  uint64_t removed = 0;    // Steiner points removed outright
  uint64_t collapsed = 0;  // pairs of neighbouring Steiner points replaced by one point between them
  uint64_t triangles_before = 0, triangles_after = 0;
  uint32_t sweeps = 0;
  double seconds = 0;
};

struct RefineReport {
  StopReason stop = StopReason::kConverged;
  std::string stop_message;  // human-readable, e.g. "no poor triangle left"
  uint32_t iterations = 0;
  uint64_t steiner_points = 0;
  uint64_t exempt_triangles = 0;  // skinny triangles kept next to small input angles
  TriangleCensus initial, final;
  double seconds_classify = 0, seconds_select = 0, seconds_insert = 0, seconds_flip = 0, seconds_total = 0;
  double seconds_resident = 0;    // iterations run in the GPU-resident loop (IterationStats::seconds_resident)
  uint64_t resident_submits = 0;  // the resident loop's submits (host round trips): one per batch unless it halted
  std::vector<IterationStats> per_iteration;
  CoarsenReport coarsen;
};

// Whether the refined mesh meets every bound asked for: refinement converged with no poor triangle left. False after
// a cap, a resource limit, the mean-quality stop, an abort, or when -Y/-YY forbade the splits the bounds needed.
// (Triangles exempt at small input angles do not count against it: no mesh can avoid them.)
inline bool meets_bounds(const RefineReport& r) { return r.stop == StopReason::kConverged && r.final.poor == 0; }

}  // namespace gdmr
