// The refinement loop, written once for every backend:
//   classify subsegments -> (none encroached?) classify triangles -> select (MIS) -> insert -> flip -> stop test
// A step API serves the viewer (one iteration per frame), the CLI (run to the end with a progress observer) and
// the tests alike.
#pragma once
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "../core/refine_report.h"
#include "backend.h"
#include "convergence_watch.h"
#include "mis.h"
#include "scaled_frame.h"

namespace gdmr {

// Coordinates far from 1 are meshed in a frame scaled by a power of two (refine/scaled_frame.h): while the Refiner
// works, the Mesh given to it, the backend's buffers and last_candidates() are in that frame (frame() says which;
// for almost every input it is the identity). run() and snapshot() hand meshes back in the input's units, with the
// input vertices exactly as given.
//
// A resource limit in a backend pass (LimitError: the --gpu-memory budget, device memory) does not escape: the run
// stops with StopReason::kResourceLimit and the mesh of the last completed iteration, like a cap.
class Refiner {
 public:
  // Called after every iteration; return false to abort.
  using Observer = std::function<bool(const IterationStats&)>;

  Refiner(Backend& backend, Mesh& mesh, const RefineOptions& opt);
  // Leaves the Mesh given to the constructor in the input's units even when run() was never called.
  ~Refiner();
  Refiner(const Refiner&) = delete;
  Refiner& operator=(const Refiner&) = delete;
  // One iteration (in the GPU-resident loop: one batch of RefineOptions::resident_batch iterations). Returns false
  // once refinement has stopped (report().stop says why).
  bool step();
  bool done() const { return done_; }
  // Runs to the end, then fetches the mesh into the Mesh given to the constructor (in the input's units).
  const RefineReport& run(const Observer& observer = {});
  // The mesh as it stands, in the input's units, into `out` (which must not be the Mesh given to the constructor).
  void snapshot(Mesh& out);
  const RefineReport& report() const { return report_; }
  Backend& backend() { return backend_; }
  const ScaledFrame& frame() const { return frame_; }
  const CandidateSet& last_candidates() const { return set_; }
  const std::vector<uint32_t>& last_winners() const { return winners_; }

 private:
  void finish(StopReason why, std::string message);
  void stop_at_limit(const std::string& what);
  void deliver(Mesh& out);  // backend mesh -> out, interrupted flips finished, back to the input's units
  void to_input_units(Mesh& out);
  bool iterate();  // step() without the resource-limit handling
  bool iterate_resident(bool& ran);  // a batch of the GPU-resident loop; ran = false when the backend has none
  void record(const IterationStats& it);
  Backend& backend_;
  Mesh& mesh_;
  RefineOptions opt_;
  HostMis mis_;
  ClaimMis claim_mis_;  // --mis device on a backend without a device MIS (the serial reference)
  CandidateSet set_;
  std::vector<uint32_t> winners_;
  RefineReport report_;
  bool done_ = false;
  uint32_t initial_vertices_ = 0;
  ConvergenceWatch watch_{0};  // the non-convergence stop (refine/convergence_watch.h)
  ScaledFrame frame_;
  std::vector<Vec2> input_points_;  // the input vertices as given, restored bit for bit when a frame was used
  bool own_mesh_in_frame_ = false;  // mesh_ still holds frame coordinates
  bool loaded_ = false;             // the backend holds the mesh (false: a limit stopped load(); mesh_ is it)
  bool flips_pending_ = false;      // a limit interrupted the flips: the host finishes them on delivery
  bool host_census_pending_ = false;  // report_.final is taken on the host when the mesh is delivered
  bool delivered_ = false;          // run() has handed the final mesh over
  bool resident_unsupported_ = false;  // the backend has no resident loop: device-MIS iterations pass by pass
  size_t observed_ = 0;             // iterations run() has shown its observer
  std::chrono::steady_clock::time_point start_;
};

}  // namespace gdmr
