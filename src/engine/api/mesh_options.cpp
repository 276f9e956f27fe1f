#include "api/mesh_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "api/cli_options.h"

namespace gdmr {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::vector<std::string> option_warnings(const MeshOptions& o) {
  std::vector<std::string> w;
  // The CLI says this about -q in its own words (api/triangle_switches.cpp); a library call names the field.
  if (o.min_angle_deg > 37)
    w.push_back("min_angle_deg " + num(o.min_angle_deg) +
                ": minimum angles above about 37 degrees may keep refinement from ending; "
                "max_steiner or max_iterations puts a limit on it");
  return w;
}

void validate_options(const MeshOptions& o) {
  // Negative means "no bound" for the angle; NaN is no number at all.
  if (std::isnan(o.min_angle_deg) || o.min_angle_deg >= 60)
    throw OptionError("min_angle_deg " + num(o.min_angle_deg) +
                      ": the minimum angle must be at least 0 and below 60 degrees");
  if (std::isnan(o.max_area)) throw OptionError("max_area nan: the maximum area must be greater than zero");
  if (std::isnan(o.mean_quality) || o.mean_quality > 1)
    throw OptionError("mean_quality " + num(o.mean_quality) + ": the mean quality lies in (0, 1]");
  if (o.no_steiner_on_segments < 0 || o.no_steiner_on_segments > 2)
    throw OptionError("no_steiner_on_segments " + std::to_string(o.no_steiner_on_segments) +
                      ": 0 (allowed), 1 (none on boundary segments, -Y) or 2 (none on any segment, -YY)");
  const auto& names = backend_names();
  if (std::find(names.begin(), names.end(), o.backend) == names.end())
    throw OptionError("unknown backend '" + o.backend + "' (choose cpu, vulkan, cuda or auto)");
}

void apply_switches(const std::string& switches, MeshOptions& o) {
  CliOptions c;
  try {
    c = parse_triangle_switches(switches);
  } catch (const UsageError& e) {
    throw OptionError(e.what());
  }
  if (c.refine_mesh) throw OptionError("-r (refine an existing mesh) is the CLI's: give the mesh as the input instead");
  if (c.quality) o.min_angle_deg = c.min_angle_deg;
  if (c.max_area > 0) o.max_area = c.max_area;
  if (c.regional_areas) o.regional_areas = true;
  if (c.conforming) o.conforming = true;
  if (c.convex_hull) o.convex_hull = true;
  if (c.no_boundary_steiner > 0) o.no_steiner_on_segments = c.no_boundary_steiner;
  if (c.max_steiner >= 0) o.max_steiner = c.max_steiner;
}

RefineOptions refine_options(const MeshOptions& o) {
  RefineOptions r;
  // A mean-quality stop measures the angle criterion's progress, so it implies one (20.7 unless given), as the
  // CLI's --mean-quality implies -q.
  r.quality = o.min_angle_deg >= 0 || o.mean_quality > 0;
  if (o.min_angle_deg >= 0) r.min_angle_deg = o.min_angle_deg;
  r.max_area = o.max_area;
  r.regional_areas = o.regional_areas;
  r.concentric_shells = o.concentric_shells;
  r.off_centres = o.off_centres;
  r.star_search = o.star_search;
  r.coarsen = o.coarsen;
  r.conforming = o.conforming;
  r.graded_order = o.graded_order;
  r.diametral_lenses = o.diametral_lenses && !o.conforming;  // -D: every diametral circle empty
  r.no_boundary_steiner = o.no_steiner_on_segments;
  r.max_steiner = o.max_steiner;
  r.max_iterations = o.max_iterations;
  r.mean_quality_stop = o.mean_quality;
  r.device_mis = o.device_mis;
  r.resident = o.resident;
  r.resident_batch = o.resident_batch;
  return r;
}

MeshOptions mesh_options_from(const CliOptions& c) {
  MeshOptions m;
  // -q without a number leaves CliOptions::min_angle_deg at Triangle's 20.7; no -q is no angle bound here.
  m.min_angle_deg = c.quality ? c.min_angle_deg : -1;
  m.max_area = c.max_area;
  m.regional_areas = c.regional_areas;
  m.conforming = c.conforming;
  m.convex_hull = c.convex_hull;
  m.strict_segments = c.strict_segments;
  m.ignore_holes = c.ignore_holes;
  m.concentric_shells = c.concentric_shells;
  m.off_centres = c.off_centres;
  m.star_search = c.star_search;
  m.coarsen = c.coarsen;
  m.diametral_lenses = c.diametral_lenses;
  m.graded_order = c.graded_order;
  m.no_steiner_on_segments = c.no_boundary_steiner;
  m.max_steiner = c.max_steiner;
  m.max_iterations = c.max_iterations;
  m.mean_quality = c.mean_quality;
  m.sizing.points = c.size_points;
  m.sizing.mesh = c.size_mesh;
  m.sizing.boundary = c.size_boundary;
  m.sizing.max = c.size_max;
  m.sizing.gradation = c.gradation;
  m.sizing.grid = c.size_grid;
  m.backend = c.backend;
  m.device = c.device;
  m.gpu_memory_budget = static_cast<uint64_t>(c.gpu_memory_mib) << 20;
  m.profile = c.profile;
  m.device_mis = c.device_mis;
  m.resident = c.resident;
  m.resident_batch = c.resident_batch;
  return m;
}

TriangulateOptions triangulate_options(const MeshOptions& o) {
  TriangulateOptions t;
  t.conforming = o.conforming;
  t.convex_hull = o.convex_hull;
  t.drop_stray_segments = !o.strict_segments;
  return t;
}

BackendRequest backend_request(const MeshOptions& o) {
  BackendRequest b;
  b.name = o.backend;
  b.device = o.device;
  b.profile = o.profile;
  b.memory_budget = o.gpu_memory_budget;
  return b;
}

}  // namespace gdmr
