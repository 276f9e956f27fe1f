#include "api/pipeline.h"

#include <utility>

#include "api/backend_select.h"
#include "coarsen/coarsen.h"
#include "core/refine_report.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "io/sizing_reader.h"
#include "refine/size_estimate.h"
#include "refine/sizing_field.h"

namespace gdmr {

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

MeshSource MeshSource::from_pslg(Pslg p) {
  MeshSource s;
  s.kind = Kind::kPslg;
  s.pslg = std::move(p);
  return s;
}

MeshSource MeshSource::from_file(std::string path, bool node) {
  MeshSource s;
  s.kind = Kind::kFile;
  s.path = std::move(path);
  s.node = node;
  return s;
}

MeshSource MeshSource::from_existing_mesh(ExistingMeshFiles files) {
  MeshSource s;
  s.kind = Kind::kExistingMesh;
  s.existing = std::move(files);
  return s;
}

MeshSource MeshSource::from_existing_mesh(ExistingMeshParts parts) {
  MeshSource s;
  s.kind = Kind::kExistingMesh;
  s.existing_parts = std::move(parts);
  return s;
}

Pipeline::Pipeline(const MeshOptions& opt) : opt_(opt) {
  validate_options(opt);
  ropt_ = gdmr::refine_options(opt);
  // The backend first: an unavailable one fails before any work on the input (a wrong --backend is reported
  // before a bad input file).
  // `auto` on a machine that may have a GPU waits for the initial mesh: the expected size decides (resolve_backend).
  if (backend_request(opt).name == "auto" && auto_may_use_gpu()) {
    auto_deferred_ = true;
  } else {
    std::string why_not;
    backend_ = make_backend(backend_request(opt), why_not);
    if (!backend_) throw OptionError(why_not);
  }
  no_refinement_.stop_message = "no refinement requested";
}

void Pipeline::resolve_backend() {
  if (!auto_deferred_) return;
  auto_deferred_ = false;
  const uint64_t expected = opt_.refines() ? estimate_refined_size(init_.mesh, ropt_).triangles : 0;
  std::string why_not;
  if (expected < kAutoGpuMinTriangles) {
    backend_ = make_cpu_backend();
    auto_note_ = "auto: cpu, about " + std::to_string(expected) + " triangles expected (a GPU pays off from " +
                 std::to_string(kAutoGpuMinTriangles) + ")";
  } else {
    backend_ = make_backend(backend_request(opt_), why_not);  // auto never fails: the cpu backend is its last choice
    auto_note_ = "auto: " + backend_->name() + ", about " + std::to_string(expected) + " triangles expected";
  }
}

Backend& Pipeline::backend() {
  resolve_backend();
  return *backend_;
}

Pipeline::~Pipeline() = default;

void Pipeline::read(MeshSource source) {
  const auto t = Clock::now();
  from_existing_ = source.kind == MeshSource::Kind::kExistingMesh;
  if (from_existing_) {
    // read_existing_mesh checks the mesh itself; its holes are carved already, so ignore_holes means nothing.
    existing_ = source.existing_parts ? prepare_existing_mesh(std::move(*source.existing_parts))
                                      : read_existing_mesh(source.existing);
    input_ = std::move(existing_.pslg);
    input_warnings_ = std::move(existing_.warnings);
  } else {
    input_ = source.kind == MeshSource::Kind::kPslg ? std::move(source.pslg)
             : source.node                          ? read_node(source.path)
                                                    : read_pslg(source.path);
    if (opt_.ignore_holes) {  // -O
      input_.holes.clear();
      input_.hole_lines.clear();
    }
    ValidateOptions vopt;
    vopt.split_crossings = !opt_.strict_segments;  // Triangle splits crossing segments at the crossing
    validate_pslg(input_, input_warnings_, vopt);
  }
  seconds_read_ = since(t);
}

void Pipeline::triangulate() {
  const auto t = Clock::now();
  if (from_existing_) {
    init_.mesh = std::move(existing_.mesh);
    init_.domain_area = existing_.domain_area;
  } else {
    init_ = gdmr::triangulate(input_, triangulate_options(opt_));
  }
  drop_segments(input_, init_.dropped_segments);  // the checker and the writers compare the two
  seconds_triangulate_ = since(t);
}

void Pipeline::build_sizing() {
  const SizingOptions& z = opt_.sizing;
  if (!z.any()) return;
  SizingSpec spec;
  if (!z.points.empty()) spec.points = read_size_points(z.points);
  Mesh background;
  if (!z.mesh.empty()) {
    read_size_mesh(z.mesh, background, spec.background_h);
    spec.background = &background;
  }
  spec.boundary_size = z.boundary;
  spec.max_size = z.max;
  spec.gradation = z.gradation;
  spec.resolution = static_cast<int>(z.grid);
  ropt_.sizing = std::make_shared<const SizingGrid>(SizingGrid::build(spec, init_.mesh));
}

void Pipeline::start_refinement() {
  if (!opt_.refines()) return;
  // Vertex attributes are interpolated at free Steiner points in the initial mesh (io/vertex_attributes.h).
  if (input_.num_point_attrs > 0) initial_ = init_.mesh;
  resolve_backend();
  refine_start_ = Clock::now();
  refiner_.emplace(*backend_, init_.mesh, ropt_);  // uploads the mesh to a GPU backend
}

void Pipeline::finish() {
  if (finished_ || !refiner_ || !refiner_->done()) return;
  refiner_->run();  // returns at once: it only fetches the final mesh
  finished_refinement();
}

void Pipeline::finished_refinement() {
  finished_ = true;
  report_ = refiner_->report();
  seconds_refine_ = since(refine_start_);  // the coarsening has its own time (CoarsenReport::seconds)
  if (coarsening_due(report_, ropt_)) {
    report_.coarsen = coarsen(init_.mesh, ropt_, &report_.final);
    report_.exempt_triangles = report_.final.exempt;
  }
}

bool Pipeline::step() {
  if (!refiner_) return false;
  const bool more = refiner_->step();
  snapshot_current_ = false;
  if (!more) finish();
  return more;
}

bool Pipeline::done() const { return !refiner_ || refiner_->done(); }

const RefineReport& Pipeline::run(const Progress& progress) {
  if (!refiner_) return no_refinement_;
  if (!finished_) {
    refiner_->run(progress);
    finished_refinement();
  }
  return report_;
}

const RefineReport& Pipeline::report() const {
  if (!refiner_) return no_refinement_;
  return finished_ ? report_ : refiner_->report();
}

double Pipeline::seconds_refine() const {
  if (refiner_ && !finished_) return since(refine_start_);
  return seconds_refine_;
}

const Mesh& Pipeline::mesh() {
  if (!refiner_ || finished_) return init_.mesh;
  if (!snapshot_current_) {
    snapshot_ = init_.mesh;
    refiner_->snapshot(snapshot_);  // in the input's units, also when the Refiner meshes in a scaled frame
    snapshot_current_ = true;
  }
  return snapshot_;
}

std::optional<SizingSummary> Pipeline::sizing() const {
  if (!ropt_.sizing) return std::nullopt;
  return SizingSummary{ropt_.sizing->min_h(), ropt_.sizing->max_h(), ropt_.sizing->nx(), ropt_.sizing->ny()};
}

void Pipeline::show_attribute_regions() { gdmr::show_attribute_regions(init_.mesh, existing_.area_regions); }
void Pipeline::restore_area_regions() { gdmr::restore_area_regions(init_.mesh, existing_.area_regions); }

CheckOptions Pipeline::check_options() const {
  CheckOptions c;
  c.pslg = &input_;
  c.expected_area = init_.domain_area;
  c.conforming = opt_.conforming && opt_.no_steiner_on_segments == 0;
  // Refinement that stopped early, or converged with triangles it could not fix, promises no bounds.
  const bool bounds_hold = refiner_ && refiner_->done() && meets_bounds(report());
  if (bounds_hold && opt_.no_steiner_on_segments == 0) {
    if (ropt_.quality) {
      c.min_angle_deg = ropt_.min_angle_deg;
      c.small_angle_deg = ropt_.shell_angle_deg;
    }
    c.max_area = ropt_.max_area;
    c.regional_areas = ropt_.regional_areas;
    c.sizing = ropt_.sizing.get();
  }
  return c;
}

CheckReport Pipeline::check() {
  const Mesh& m = mesh();
  return check_mesh(m, check_options());
}

}  // namespace gdmr
