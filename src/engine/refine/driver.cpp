#include "refine/driver.h"

#include <algorithm>
#include <stdexcept>

#include "core/error.h"
#include "core/mesh_ops.h"

namespace gdmr {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Why refinement converged, from the census of the classify pass that found no candidate. A poor triangle that
// yields no candidate (its circumcentre cannot be located, or its split is below floating-point resolution) is
// said, never hidden.
std::string converged_message(const TriangleCensus& census) {
  if (census.poor) return std::to_string(census.poor) + " poor triangles left that no insertion can fix";
  return census.exempt ? "no poor triangle left except next to small input angles" : "no poor triangle left";
}

// Lawson flips over every edge until the mesh is Delaunay again (after flips a resource limit interrupted).
void finish_flips(Mesh& m) {
  std::vector<uint32_t> dirty;
  dirty.reserve(3 * size_t(m.num_triangles()));
  for (uint32_t t = 0; t < m.num_triangles(); ++t)
    for (uint32_t i = 0; i < 3; ++i) dirty.push_back(GDMR_EDGE_REF(t, i));
  while (!dirty.empty()) {
    const uint32_t e = dirty.back();
    dirty.pop_back();
    if (edge_needs_flip(m, e)) flip_edge(m, e, dirty);
  }
}
}  // namespace

Refiner::Refiner(Backend& backend, Mesh& mesh, const RefineOptions& opt)
    : backend_(backend), mesh_(mesh), opt_(opt), frame_(ScaledFrame::for_points(mesh.points)) {
  start_ = Clock::now();
  initial_vertices_ = mesh.num_vertices();
  watch_ = ConvergenceWatch(mesh.num_triangles());
  if (!frame_.identity()) {
    input_points_.assign(mesh.points.begin(), mesh.points.begin() + mesh.num_input_vertices);
    frame_.to_frame(mesh_);
    frame_.to_frame(opt_);
    own_mesh_in_frame_ = true;
  }
  try {
    backend_.load(mesh_, opt_);
    loaded_ = true;
    report_.initial = backend_.census();
  } catch (const LimitError& e) {
    // Not even the initial mesh fits: it is still here, untouched, and is the mesh so far.
    loaded_ = false;
    report_.initial = host_census(mesh_, opt_);
    stop_at_limit(e.what());
  } catch (...) {
    to_input_units(mesh_);  // no destructor will run: leave the caller's mesh as it came
    throw;
  }
}

// Only undoes the frame (no fetch): the Mesh given is then what it would be without one.
Refiner::~Refiner() {
  if (own_mesh_in_frame_) to_input_units(mesh_);
}

void Refiner::finish(StopReason why, std::string message) {
  done_ = true;
  report_.stop = why;
  report_.stop_message = std::move(message);
  report_.final = backend_.census();
  report_.exempt_triangles = report_.final.exempt;
  report_.steiner_points = backend_.num_vertices() - initial_vertices_;
}

void Refiner::stop_at_limit(const std::string& what) {
  done_ = true;
  report_.stop = StopReason::kResourceLimit;
  report_.stop_message = what;
  report_.final = report_.initial;
  report_.steiner_points = 0;
  if (loaded_) {
    report_.steiner_points = backend_.num_vertices() - initial_vertices_;
    // The census pass allocates nothing; should it still fail, deliver() takes the census on the host.
    host_census_pending_ = flips_pending_;
    try {
      if (!flips_pending_) report_.final = backend_.census();
    } catch (const LimitError&) {
      host_census_pending_ = true;
    }
  }
  report_.exempt_triangles = report_.final.exempt;
}

void Refiner::deliver(Mesh& out) {
  if (loaded_) backend_.fetch(out);
  if (flips_pending_) finish_flips(out);
  if (host_census_pending_) {
    report_.final = host_census(out, opt_);
    report_.exempt_triangles = report_.final.exempt;
  }
  to_input_units(out);
}

void Refiner::to_input_units(Mesh& out) {
  if (&out == &mesh_) {
    own_mesh_in_frame_ = false;
    delivered_ = true;
  }
  if (frame_.identity()) return;
  frame_.to_input(out);
  // A coordinate far below the largest may have lost bits in the frame (it became subnormal): the input vertices
  // are given back as they came, whatever happened to them.
  std::copy(input_points_.begin(), input_points_.end(), out.points.begin());
}

void Refiner::snapshot(Mesh& out) {
  if (&out == &mesh_) throw std::invalid_argument("Refiner::snapshot: the target is the mesh being refined");
  out = mesh_;  // the tables a GPU backend does not hold, and all of it for the in-place cpu backend
  if (delivered_) return;  // mesh_ is the final mesh, in the input's units already
  const TriangleCensus final = report_.final;
  const uint64_t exempt = report_.exempt_triangles;
  deliver(out);
  report_.final = final;  // the census of the refiner's own mesh, which deliver(mesh_) will still take
  report_.exempt_triangles = exempt;
}

bool Refiner::step() {
  if (done_) return false;
  try {
    return iterate();
  } catch (const LimitError& e) {
    stop_at_limit(e.what());
    return false;
  }
}

bool Refiner::iterate() {
  if (opt_.max_iterations >= 0 && report_.iterations >= opt_.max_iterations) {
    finish(StopReason::kIterationCap, "iteration cap of " + std::to_string(opt_.max_iterations) + " reached");
    return false;
  }
  if (opt_.device_mis && opt_.resident && !opt_.compare_mis && !resident_unsupported_) {
    bool ran = false;
    const bool more = iterate_resident(ran);
    if (ran) return more;
    resident_unsupported_ = true;
  }
  IterationStats it;
  it.iteration = report_.iterations;
  auto t0 = Clock::now();
  set_.clear();
  backend_.classify_segments(set_);
  it.segment_phase = !set_.cands.empty();
  TriangleCensus census;
  if (!it.segment_phase) {
    census = backend_.classify_triangles(set_);
    it.poor = census.poor;
    it.poor_area = census.poor_area;
    it.worst_ratio = census.worst_ratio;
    if (opt_.mean_quality_stop > 0 && census.mean_quality >= opt_.mean_quality_stop) {
      it.seconds_classify = since(t0);
      report_.seconds_classify += it.seconds_classify;
      finish(StopReason::kMeanQuality, "mean quality reached the threshold");
      return false;
    }
  }
  it.seconds_classify = since(t0);
  it.candidates = set_.cands.size();
  if (set_.cands.empty()) {
    report_.seconds_classify += it.seconds_classify;
    finish(StopReason::kConverged, converged_message(census));
    return false;
  }

  auto t1 = Clock::now();
  if (opt_.device_mis) {
    if (!backend_.select_on_device(set_, winners_)) {
      const std::vector<uint32_t>& picked = claim_mis_.select(set_, backend_.num_triangles());
      winners_.assign(picked.begin(), picked.end());
    }
  } else {
    const std::vector<uint32_t>& picked = mis_.select(set_, backend_.num_triangles());
    winners_.assign(picked.begin(), picked.end());
    it.host_mis_winners = winners_.size();
  }
  bool capped = false;
  if (opt_.max_steiner >= 0) {
    const int64_t room = opt_.max_steiner - static_cast<int64_t>(backend_.num_vertices() - initial_vertices_);
    if (static_cast<int64_t>(winners_.size()) > room) {
      winners_.resize(static_cast<size_t>(std::max<int64_t>(room, 0)));
      capped = true;
    }
  }
  it.seconds_select = since(t1);
  it.winners = winners_.size();
  // Outside the timed selection: the host greedy set on the same candidates, for comparing the sets' sizes.
  if (opt_.device_mis && opt_.compare_mis) it.host_mis_winners = mis_.select(set_, backend_.num_triangles()).size();

  auto t2 = Clock::now();
  backend_.insert(set_, winners_);
  it.seconds_insert = since(t2);
  auto t3 = Clock::now();
  try {
    it.flips = backend_.flip();
  } catch (const LimitError&) {
    // The points are in and the mesh is a valid triangulation, not yet Delaunay: the host finishes the flips when
    // the mesh is delivered, which completes this iteration.
    flips_pending_ = true;
    it.triangles = backend_.num_triangles();
    record(it);
    throw;
  }
  it.seconds_flip = since(t3);
  it.triangles = backend_.num_triangles();
  record(it);
  if (capped) finish(StopReason::kSteinerCap, "Steiner point cap of " + std::to_string(opt_.max_steiner) + " reached");
  return !done_;
}

bool Refiner::iterate_resident(bool& ran) {
  uint32_t batch = std::max<uint32_t>(opt_.resident_batch, 1);
  if (opt_.max_iterations >= 0)
    batch = static_cast<uint32_t>(std::min<int64_t>(batch, opt_.max_iterations - int64_t(report_.iterations)));
  uint64_t room = UINT64_MAX;
  if (opt_.max_steiner >= 0)
    room = static_cast<uint64_t>(std::max<int64_t>(opt_.max_steiner - int64_t(backend_.num_vertices() - initial_vertices_), 0));
  const auto t0 = Clock::now();
  ResidentBatch b;
  // Iterations the batch completed count even when a resource limit ends it.
  auto record_batch = [&] {
    const double each = b.iterations.empty() ? 0 : since(t0) / b.iterations.size();
    for (const DeviceIteration& d : b.iterations) {
      IterationStats it;
      it.iteration = report_.iterations;
      it.resident = true;
      it.segment_phase = d.segment_phase;
      it.candidates = d.candidates;
      it.winners = d.winners;
      it.flips = d.flips;
      it.triangles = d.triangles;
      it.poor = d.census.poor;
      it.poor_area = d.census.poor_area;
      it.worst_ratio = d.census.worst_ratio;
      it.seconds_resident = each;
      record(it);
    }
    report_.resident_submits += b.submits;
    if (b.iterations.empty()) report_.seconds_resident += since(t0);
  };
  try {
    ran = backend_.run_resident(batch, room, opt_.mean_quality_stop, b);
  } catch (const LimitError&) {
    record_batch();
    throw;
  }
  if (!ran) return false;
  record_batch();
  switch (b.halt) {
    case ResidentBatch::Halt::kNone: return !done_;  // the convergence watch may have stopped it
    case ResidentBatch::Halt::kMeanQuality: finish(StopReason::kMeanQuality, "mean quality reached the threshold"); return false;
    case ResidentBatch::Halt::kSteinerCap:
      finish(StopReason::kSteinerCap, "Steiner point cap of " + std::to_string(opt_.max_steiner) + " reached");
      return false;
    case ResidentBatch::Halt::kConverged: break;
  }
  finish(StopReason::kConverged, converged_message(b.last_census));
  return false;
}

void Refiner::record(const IterationStats& it) {
  report_.seconds_classify += it.seconds_classify;
  report_.seconds_select += it.seconds_select;
  report_.seconds_insert += it.seconds_insert;
  report_.seconds_flip += it.seconds_flip;
  report_.seconds_resident += it.seconds_resident;
  ++report_.iterations;
  report_.per_iteration.push_back(it);
  if (done_) return;
  if (auto stop = watch_.observe({it.segment_phase, it.poor, it.poor_area, it.triangles}))
    finish(StopReason::kNotConverging, *stop);
}

const RefineReport& Refiner::run(const Observer& observer) {
  bool more = true;
  while (more) {
    more = step();
    bool abort = false;
    // A resident batch completes several iterations in one step: the observer sees each of them.
    for (; observed_ < report_.per_iteration.size() && !abort; ++observed_)
      abort = observer && !observer(report_.per_iteration[observed_]);
    if (abort && !done_) {
      finish(StopReason::kAborted, "aborted by the caller");
      break;
    }
    if (abort) break;
  }
  if (!delivered_) deliver(mesh_);  // once: a second run() finds the mesh already in the input's units
  report_.seconds_total = since(start_);
  return report_;
}

}  // namespace gdmr
