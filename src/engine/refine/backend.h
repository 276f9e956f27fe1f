// The passes a refinement backend implements. The driver (driver.h) owns the loop and calls these in order;
// a backend never decides what to do next. The serial CPU backend is the reference every other backend is
// tested against pass by pass.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "../core/mesh.h"
#include "../core/refine_options.h"
#include "../core/refine_report.h"
#include "candidates.h"

namespace gdmr {

// One iteration of the GPU-resident loop as the device recorded it (--mis device; layout.h GDMR_STAT_*).
struct DeviceIteration {
  bool segment_phase = false;
  uint64_t candidates = 0, winners = 0, flips = 0, triangles = 0;
  uint32_t flip_rounds = 0;
  TriangleCensus census;  // of the triangle phase's classify (zero in a segment phase)
};

// What a batch of resident iterations did, and why it ended before the iterations asked for, if it did.
struct ResidentBatch {
  enum class Halt { kNone, kConverged, kMeanQuality, kSteinerCap };
  std::vector<DeviceIteration> iterations;  // completed, in order
  Halt halt = Halt::kNone;
  TriangleCensus last_census;  // kConverged / kMeanQuality: the census of the classify that found nothing to do
  uint32_t submits = 0;        // command submissions (Vulkan) or host synchronisations (CUDA) the batch took
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string name() const = 0;
  // Takes the initial mesh. The CPU backend refines `mesh` in place; a GPU backend uploads it and leaves the
  // host copy untouched until fetch().
  virtual void load(Mesh& mesh, const RefineOptions& opt) = 0;
  // Pass 1: every subsegment whose diametral circle holds the apex of an adjacent triangle becomes a split
  // candidate (midpoint or concentric-shell point) with its footprint.
  virtual void classify_segments(CandidateSet& out) = 0;
  // Pass 2: poor triangles (angle or area) get their circumcentre located; a circumcentre that encroaches a
  // subsegment (or lies beyond one) is replaced by that subsegment's split. Emits candidates with footprints.
  virtual TriangleCensus classify_triangles(CandidateSet& out) = 0;
  // Device-side MIS (--mis device): picks an independent set among the candidates the last classify pass left on
  // the device (`set` is their host copy) with the claim passes, and returns the winners in ClaimMis order
  // (refine/mis.h). False when the backend has no device MIS; the driver then runs ClaimMis on the host.
  virtual bool select_on_device(const CandidateSet& set, std::vector<uint32_t>& winners) { return false; }
  // The GPU-resident loop (RefineOptions::resident): up to `iterations` whole iterations with the device MIS —
  // the same rule, order and mesh as classify / select_on_device / insert / flip pass by pass — recorded on the
  // device, the host reading one small state block per submit. `steiner_room`: Steiner points still allowed
  // (UINT64_MAX: no cap); `mean_quality_stop` as RefineOptions. Buffers grow between submits when the device finds
  // them short. Completed iterations are in `out` even when a LimitError ends the batch. False when the backend
  // has no resident loop (the driver then runs the passes one by one).
  virtual bool run_resident(uint32_t iterations, uint64_t steiner_room, double mean_quality_stop, ResidentBatch& out) {
    return false;
  }
  // Pass 3: inserts the winners (1-to-3 or edge splits). Winners' footprints are pairwise disjoint.
  virtual void insert(const CandidateSet& set, std::span<const uint32_t> winners) = 0;
  // Pass 4: edge flips until no unconstrained edge is locally non-Delaunay. Returns the number of flips.
  virtual uint64_t flip() = 0;
  // Quality census without emitting candidates (used once at the start and for the final report).
  virtual TriangleCensus census() = 0;
  // Brings the mesh to host memory.
  virtual void fetch(Mesh& out) = 0;
  virtual uint32_t num_triangles() const = 0;
  virtual uint32_t num_vertices() const = 0;
};

std::unique_ptr<Backend> make_cpu_backend();

// The census of a host mesh, by the serial reference: for when the backend cannot give one, and after an edit on
// the host (the coarsening).
inline TriangleCensus host_census(Mesh& m, const RefineOptions& opt) {
  const std::unique_ptr<Backend> cpu = make_cpu_backend();
  cpu->load(m, opt);  // reads the mesh, changes nothing
  return cpu->census();
}

}  // namespace gdmr
