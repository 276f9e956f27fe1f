#include "api/mesher.h"

#include <chrono>
#include <cstdio>
#include <optional>

#include "api/backend_select.h"
#include "io/pslg_validate.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

struct Mesher::State {
  MeshOptions opt;
  RefineOptions ropt;
  Pslg input;
  std::unique_ptr<Backend> backend;
  InitialTriangulation init;
  Mesh initial;  // a copy of the initial mesh when the input has vertex attributes (their interpolation needs it)
  // The Refiner holds references to *backend and init.mesh: State lives on the heap and never moves.
  std::optional<Refiner> refiner;
  RefineReport no_refinement;  // the report when refinement was not asked for
  bool finished = false;       // Refiner::run has fetched the final mesh into init.mesh
  // Mid-run, the mesh as it stands: init.mesh is the Refiner's (the CPU backend refines it in place, a GPU backend
  // holds a newer one), so a copy with the backend's arrays fetched into it, as the viewer does.
  Mesh snapshot;
  bool snapshot_current = false;
  MeshStats base;              // what is known before refinement: backend, warnings, times
  Clock::time_point refine_start;
  // Fetches the final mesh once refinement has stopped (Refiner::run returns at once when it has).
  void finish() {
    if (finished || !refiner || !refiner->done()) return;
    refiner->run();
    finished = true;
    base.seconds_refine = since(refine_start);
  }
};

Mesher::Mesher(Pslg input, const MeshOptions& opt) : s_(std::make_unique<State>()) {
  State& s = *s_;
  validate_options(opt);
  s.opt = opt;
  s.ropt = refine_options(opt);
  if (opt.min_angle_deg > 34)
    s.base.warnings.push_back("min_angle_deg " + num(opt.min_angle_deg) +
                              ": minimum angles above about 34 degrees may keep refinement from ending; "
                              "max_steiner or max_iterations puts a limit on it");

  // The backend first, as the CLI does: an unavailable one fails before any work on the input.
  std::string why_not;
  s.backend = make_backend(backend_request(opt), why_not);
  if (!s.backend) throw OptionError(why_not);
  s.base.backend = s.backend->name();

  auto t = Clock::now();
  s.input = std::move(input);
  ValidateOptions vopt;
  vopt.split_crossings = !opt.strict_segments;
  validate_pslg(s.input, s.base.warnings, vopt);
  s.base.seconds_validate = since(t);

  t = Clock::now();
  s.init = triangulate(s.input, triangulate_options(opt));
  drop_segments(s.input, s.init.dropped_segments);  // segments outside the domain, dropped with a warning
  s.base.seconds_triangulate = since(t);
  s.base.warnings.insert(s.base.warnings.end(), s.init.warnings.begin(), s.init.warnings.end());
  s.base.domain_area = s.init.domain_area;

  s.no_refinement.stop_message = "no refinement requested";
  if (s.input.num_point_attrs > 0) s.initial = s.init.mesh;
  if (opt.refines()) {
    s.refine_start = Clock::now();
    s.refiner.emplace(*s.backend, s.init.mesh, s.ropt);  // uploads the mesh to a GPU backend
  }
}

Mesher::~Mesher() = default;
Mesher::Mesher(Mesher&&) noexcept = default;
Mesher& Mesher::operator=(Mesher&&) noexcept = default;

bool Mesher::step() {
  State& s = *s_;
  if (!s.refiner) return false;
  const bool more = s.refiner->step();
  s.snapshot_current = false;
  if (!more) s.finish();
  return more;
}

bool Mesher::done() const { return !s_->refiner || s_->refiner->done(); }

const RefineReport& Mesher::run(const Progress& progress) {
  State& s = *s_;
  if (!s.refiner) return s.no_refinement;
  if (!s.finished) {
    s.refiner->run(progress);
    s.finished = true;
    s.base.seconds_refine = since(s.refine_start);
  }
  return s.refiner->report();
}

const RefineReport& Mesher::report() const { return s_->refiner ? s_->refiner->report() : s_->no_refinement; }

const Mesh& Mesher::mesh() {
  State& s = *s_;
  if (!s.refiner || s.finished) return s.init.mesh;
  if (!s.snapshot_current) {
    s.snapshot = s.init.mesh;
    s.refiner->snapshot(s.snapshot);  // in the input's units, also when the Refiner meshes in a scaled frame
    s.snapshot_current = true;
  }
  return s.snapshot;
}

MeshArrays Mesher::arrays() {
  const Mesh& m = mesh();
  return mesh_arrays(m, &s_->input, s_->initial.num_triangles() ? &s_->initial : nullptr);
}

MeshStats Mesher::stats() {
  const Mesh& m = mesh();
  const State& s = *s_;
  MeshStats st = s.base;
  st.refined = s.refiner.has_value();
  st.refine = report();
  if (st.refined) {
    st.bounds_met = st.refine.stop == StopReason::kConverged && done() && st.refine.final.poor == 0;
    if (!done()) st.seconds_refine = since(s.refine_start);
  }
  st.quality = quality_stats(m);
  st.triangles = m.num_triangles();
  st.vertices = m.num_vertices();
  st.steiner_points = m.num_steiner();
  st.subsegments = count_subsegments(m);
  return st;
}

CheckReport Mesher::check() {
  const Mesh& m = mesh();
  const State& s = *s_;
  // The CLI's --check (run_job.cpp): -Y/-YY may leave encroached subsegments, and with them bad angles.
  CheckOptions c;
  c.pslg = &s.input;
  c.expected_area = s.init.domain_area;
  c.conforming = s.opt.conforming && s.opt.no_steiner_on_segments == 0;
  const bool converged = s.refiner && s.refiner->done() && s.refiner->report().stop == StopReason::kConverged;
  if (converged && s.opt.no_steiner_on_segments == 0) {
    if (s.ropt.quality) {
      c.min_angle_deg = s.ropt.min_angle_deg;
      c.small_angle_deg = s.ropt.shell_angle_deg;
    }
    c.max_area = s.ropt.max_area;
    c.regional_areas = s.ropt.regional_areas;
  }
  return check_mesh(m, c);
}

const Pslg& Mesher::input() const { return s_->input; }
const MeshOptions& Mesher::options() const { return s_->opt; }
Backend& Mesher::backend() { return *s_->backend; }

MeshResult refine(Pslg input, const MeshOptions& opt, const Mesher::Progress& progress) {
  Mesher m(std::move(input), opt);
  m.run(progress);
  MeshResult r;
  r.mesh = m.arrays();
  r.stats = m.stats();
  return r;
}

}  // namespace gdmr
