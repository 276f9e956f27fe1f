#include "api/mesher.h"

#include <utility>

#include "api/mesh_arrays.h"

namespace gdmr {

Mesher::Mesher(Pslg input, const MeshOptions& opt) : Mesher(MeshSource::from_pslg(std::move(input)), opt) {}

Mesher::Mesher(MeshSource source, const MeshOptions& opt) : p_(std::make_unique<Pipeline>(opt)) {
  option_warnings_ = option_warnings(opt);
  p_->read(std::move(source));
  p_->triangulate();
  p_->build_sizing();
  p_->start_refinement();
}

Mesher::~Mesher() = default;
Mesher::Mesher(Mesher&&) noexcept = default;
Mesher& Mesher::operator=(Mesher&&) noexcept = default;

bool Mesher::step() { return p_->step(); }
bool Mesher::done() const { return p_->done(); }
const RefineReport& Mesher::run(const Progress& progress) { return p_->run(progress); }
const RefineReport& Mesher::report() const { return p_->report(); }
const Mesh& Mesher::mesh() { return p_->mesh(); }

MeshArrays Mesher::arrays() {
  const Mesh& m = mesh();
  return mesh_arrays(m, &p_->input(), p_->initial_mesh());
}

MeshStats Mesher::stats() {
  const Mesh& m = mesh();
  const Pipeline& p = *p_;
  MeshStats st;
  st.backend = p_->backend().name();
  st.warnings = option_warnings_;
  st.warnings.insert(st.warnings.end(), p.input_warnings().begin(), p.input_warnings().end());
  st.warnings.insert(st.warnings.end(), p.triangulation_warnings().begin(), p.triangulation_warnings().end());
  st.domain_area = p.domain_area();
  st.seconds_validate = p.seconds_read();
  st.seconds_triangulate = p.seconds_triangulate();
  st.seconds_refine = p.seconds_refine();
  st.refined = p.refining();
  st.refine = report();
  if (st.refined) st.bounds_met = done() && meets_bounds(st.refine);
  st.quality = quality_stats(m);
  st.triangles = m.num_triangles();
  st.vertices = m.num_vertices();
  st.steiner_points = m.num_steiner();
  st.subsegments = count_subsegments(m);
  return st;
}

CheckReport Mesher::check() { return p_->check(); }

const Pslg& Mesher::input() const { return p_->input(); }
const MeshOptions& Mesher::options() const { return p_->options(); }
Backend& Mesher::backend() { return p_->backend(); }

MeshResult refine(Pslg input, const MeshOptions& opt, const Mesher::Progress& progress) {
  Mesher m(std::move(input), opt);
  m.run(progress);
  MeshResult r;
  r.mesh = m.arrays();
  r.stats = m.stats();
  return r;
}

}  // namespace gdmr
