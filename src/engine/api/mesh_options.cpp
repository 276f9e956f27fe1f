#include "api/mesh_options.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gdmr {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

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

RefineOptions refine_options(const MeshOptions& o) {
  RefineOptions r;
  // A mean-quality stop measures the angle criterion's progress, so it implies one (20.7 unless given), as the
  // CLI's --mean-quality implies -q.
  r.quality = o.min_angle_deg >= 0 || o.mean_quality > 0;
  if (o.min_angle_deg >= 0) r.min_angle_deg = o.min_angle_deg;
  r.max_area = o.max_area;
  r.regional_areas = o.regional_areas;
  r.concentric_shells = o.concentric_shells;
  r.no_boundary_steiner = o.no_steiner_on_segments;
  r.max_steiner = o.max_steiner;
  r.max_iterations = o.max_iterations;
  r.mean_quality_stop = o.mean_quality;
  return r;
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
