#include "session.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "backends/vulkan/vk_backend.h"
#include "check/checker.h"
#include "coarsen/coarsen.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "io/vtu_writer.h"

namespace gdmr {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

const char* to_string(BackendChoice b) { return b == BackendChoice::kVulkan ? "vulkan" : "cpu"; }

bool SessionSettings::operator==(const SessionSettings& o) const {
  const RefineOptions &a = refine, &b = o.refine;
  return a.quality == b.quality && a.min_angle_deg == b.min_angle_deg && a.max_area == b.max_area &&
         a.regional_areas == b.regional_areas && a.concentric_shells == b.concentric_shells &&
         a.shell_angle_deg == b.shell_angle_deg && a.no_boundary_steiner == b.no_boundary_steiner &&
         a.max_steiner == b.max_steiner && a.max_iterations == b.max_iterations &&
         a.mean_quality_stop == b.mean_quality_stop && triangulate.conforming == o.triangulate.conforming &&
         triangulate.convex_hull == o.triangulate.convex_hull && backend == o.backend;
}

Session::Session(VkContext& ctx) : ctx_(ctx) {}
Session::~Session() = default;

void Session::open(const std::string& path, const SessionSettings& settings) {
  // Everything is built aside first, so a bad file leaves the current session untouched.
  Pslg pslg = ends_with(path, ".node") ? read_node(path) : read_pslg(path);
  std::vector<std::string> warnings;
  validate_pslg(pslg, warnings);
  const auto t = Clock::now();
  InitialTriangulation init = triangulate(pslg, settings.triangulate);
  drop_segments(pslg, init.dropped_segments);  // segments outside the domain (dropped with a warning)
  const double seconds = since(t);

  refiner_.reset();
  path_ = path;
  pslg_ = std::move(pslg);
  initial_ = std::move(init);
  warnings_ = std::move(warnings);
  warnings_.insert(warnings_.end(), initial_.warnings.begin(), initial_.warnings.end());
  triangulate_seconds_ = seconds;
  bounds_ = WorldBounds{};
  if (!initial_.mesh.points.empty()) {
    bounds_ = {initial_.mesh.points[0].x, initial_.mesh.points[0].y, initial_.mesh.points[0].x,
               initial_.mesh.points[0].y};
    for (const Vec2& p : initial_.mesh.points) {
      bounds_.x0 = std::min(bounds_.x0, p.x);
      bounds_.y0 = std::min(bounds_.y0, p.y);
      bounds_.x1 = std::max(bounds_.x1, p.x);
      bounds_.y1 = std::max(bounds_.y1, p.y);
    }
  }
  settings_ = settings;
  start();
}

void Session::restart(const SessionSettings& settings) {
  if (path_.empty()) return;
  const bool retriangulate = settings.triangulate.conforming != settings_.triangulate.conforming ||
                             settings.triangulate.convex_hull != settings_.triangulate.convex_hull;
  if (retriangulate) {
    open(path_, settings);
    return;
  }
  settings_ = settings;
  start();
}

void Session::start() {
  refiner_.reset();
  if (settings_.backend == BackendChoice::kVulkan) {
    if (!vk_) vk_ = make_vulkan_backend(VulkanBackendOptions{.context = &ctx_});
    backend_ = vk_.get();
  } else {
    if (!cpu_) cpu_ = make_cpu_backend();
    backend_ = cpu_.get();
  }
  mesh_ = initial_.mesh;
  coarsen_ = {};
  coarse_ = coarse_frame_ = Mesh{};
  refiner_ = std::make_unique<Refiner>(*backend_, mesh_, settings_.refine);
  last_step_inserted_ = false;
  last_step_seconds_ = 0;
}

bool Session::step() {
  if (!refiner_ || refiner_->done()) return false;
  const uint32_t before = refiner_->report().iterations;
  const auto t = Clock::now();
  const bool more = refiner_->step();
  last_step_inserted_ = refiner_->report().iterations > before;
  if (!more) coarsen_final();
  last_step_seconds_ = since(t);  // the coarsening, where the last step ran it, included
  return more;
}

void Session::coarsen_final() {
  if (coarsen_.ran || !coarsening_due(refiner_->report(), settings_.refine)) return;
  refiner_->snapshot(coarse_);  // in the input's units, as the CLI coarsens it
  coarsen_ = coarsen(coarse_, settings_.refine, &coarse_census_);
  coarse_frame_ = coarse_;
  refiner_->frame().to_frame(coarse_frame_);
}

std::string Session::backend_name() const { return backend_ ? backend_->name() : std::string("none"); }

uint32_t Session::num_triangles() const {
  if (coarsen_.ran) return coarse_.num_triangles();
  return backend_ && refiner_ ? backend_->num_triangles() : 0;
}
uint32_t Session::num_vertices() const {
  if (coarsen_.ran) return coarse_.num_vertices();
  return backend_ && refiner_ ? backend_->num_vertices() : 0;
}
uint32_t Session::num_steiner() const { return num_vertices() - std::min(num_vertices(), mesh_.num_input_vertices); }

const VulkanBackendApi* Session::vulkan() const {
  return refiner_ && backend_ == vk_.get() && vk_ && !coarsen_.ran ? vk_.get() : nullptr;
}

// In the input's units, whichever backend runs and whatever frame the Refiner meshes in.
const Mesh& Session::current_mesh() {
  if (!refiner_) return mesh_;
  if (coarsen_.ran) return coarse_;
  refiner_->snapshot(fetched_);
  return fetched_;
}

WorldBounds Session::bounds() const {
  if (!refiner_ || refiner_->frame().identity()) return bounds_;
  const Vec2 lo = refiner_->frame().to_frame({bounds_.x0, bounds_.y0});
  const Vec2 hi = refiner_->frame().to_frame({bounds_.x1, bounds_.y1});
  return {lo.x, lo.y, hi.x, hi.y};
}

std::vector<std::string> Session::save_triangle(const std::string& base, const TriangleOutputOptions& o) {
  return write_triangle_files(base, current_mesh(), pslg_, o);
}

void Session::save_vtu(const std::string& path) { write_vtu(path, current_mesh(), &pslg_); }

}  // namespace gdmr

namespace gdmr {

std::string Session::check(bool& ok) {
  CheckOptions c;
  c.pslg = &pslg_;
  c.expected_area = initial_.domain_area;
  const RefineOptions& r = settings_.refine;
  // As the CLI: -Y/-YY may leave encroached subsegments, and a run that stopped early need not meet the bounds.
  c.conforming = settings_.triangulate.conforming && r.no_boundary_steiner == 0;
  const bool bounds = done() && meets_bounds(report()) && r.no_boundary_steiner == 0;  // as the CLI
  if (bounds) {
    if (r.quality) {
      c.min_angle_deg = r.min_angle_deg;
      c.small_angle_deg = r.shell_angle_deg;
    }
    c.max_area = r.max_area;
    c.regional_areas = r.regional_areas;
  }
  const CheckReport cr = check_mesh(current_mesh(), c);
  ok = cr.ok;
  if (!cr.ok) {
    std::string text = "check FAILED: " + std::to_string(cr.num_errors) + " problems";
    for (size_t i = 0; i < cr.errors.size() && i < 5; ++i) text += "\n  " + cr.errors[i];
    return text;
  }
  std::string text = "check ok: valid, Delaunay";
  if (c.conforming) text += " (conforming)";
  text += ", conforms to the input, area as expected";
  if (c.min_angle_deg > 0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, ", every angle >= %g deg", c.min_angle_deg);
    text += buf;
    if (cr.exempt_triangles) text += " except " + std::to_string(cr.exempt_triangles) + " exempt";
  }
  if (c.max_area > 0 || c.regional_areas) text += ", area bounds met";
  if (!bounds) text += " (bounds not checked: refinement has not converged)";
  return text;
}

}  // namespace gdmr
