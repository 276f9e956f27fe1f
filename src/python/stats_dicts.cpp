#include "stats_dicts.h"

#include <pybind11/stl.h>

namespace gdmr::python {

namespace {

py::dict census_dict(const TriangleCensus& c) {
  py::dict d;
  d["triangles"] = c.triangles;
  d["poor"] = c.poor;
  d["exempt"] = c.exempt;
  d["rejected"] = c.rejected;
  d["mean_quality"] = c.mean_quality;
  d["worst_ratio"] = c.worst_ratio;
  return d;
}

py::dict quality_dict(const QualityStats& q) {
  py::dict d;
  d["min_angle"] = q.min_angle_deg;
  d["max_angle"] = q.max_angle_deg;
  d["mean_quality"] = q.mean_quality;
  d["min_quality"] = q.min_quality;
  d["max_radius_edge"] = q.max_radius_edge;
  d["min_area"] = q.min_area;
  d["max_area"] = q.max_area;
  d["total_area"] = q.total_area;
  d["shortest_edge"] = q.shortest_edge;
  d["longest_edge"] = q.longest_edge;
  d["max_aspect_ratio"] = q.max_aspect_ratio;
  d["min_angle_histogram"] = std::vector<uint64_t>(q.min_angle_histogram.begin(), q.min_angle_histogram.end());
  return d;
}

}  // namespace

py::dict iteration_dict(const IterationStats& it) {
  py::dict d;
  d["iteration"] = it.iteration;
  d["segment_phase"] = it.segment_phase;
  d["candidates"] = it.candidates;
  d["winners"] = it.winners;
  d["flips"] = it.flips;
  d["triangles"] = it.triangles;
  d["poor"] = it.poor;
  d["worst_ratio"] = it.worst_ratio;
  d["seconds_classify"] = it.seconds_classify;
  d["seconds_select"] = it.seconds_select;
  d["seconds_insert"] = it.seconds_insert;
  d["seconds_flip"] = it.seconds_flip;
  return d;
}

py::dict stats_dict(const MeshStats& s) {
  const RefineReport& r = s.refine;
  py::dict d;
  d["backend"] = s.backend;
  d["refined"] = s.refined;
  d["bounds_met"] = s.bounds_met;
  d["stop"] = s.refined ? std::string(to_string(r.stop)) : std::string("none");
  d["stop_message"] = r.stop_message;
  d["iterations"] = r.iterations;
  d["triangles"] = s.triangles;
  d["vertices"] = s.vertices;
  d["steiner_points"] = s.steiner_points;
  d["subsegments"] = s.subsegments;
  d["exempt_triangles"] = r.exempt_triangles;
  d["domain_area"] = s.domain_area;
  d["quality"] = quality_dict(s.quality);
  d["census_initial"] = census_dict(r.initial);
  d["census_final"] = census_dict(r.final);
  d["seconds_validate"] = s.seconds_validate;
  d["seconds_triangulate"] = s.seconds_triangulate;
  d["seconds_refine"] = s.seconds_refine;
  d["seconds_classify"] = r.seconds_classify;
  d["seconds_select"] = r.seconds_select;
  d["seconds_insert"] = r.seconds_insert;
  d["seconds_flip"] = r.seconds_flip;
  py::dict c;  // coarsen/coarsen.h: the Steiner points removed once the bounds held
  c["ran"] = r.coarsen.ran;
  c["removed"] = r.coarsen.removed;
  c["collapsed"] = r.coarsen.collapsed;
  c["triangles_before"] = r.coarsen.triangles_before;
  c["triangles_after"] = r.coarsen.triangles_after;
  c["sweeps"] = r.coarsen.sweeps;
  c["seconds"] = r.coarsen.seconds;
  d["coarsen"] = c;
  d["warnings"] = s.warnings;
  py::list per;
  for (const IterationStats& it : r.per_iteration) per.append(iteration_dict(it));
  d["per_iteration"] = per;
  return d;
}

py::dict check_dict(const CheckReport& c) {
  py::dict d;
  d["ok"] = c.ok;
  d["num_errors"] = c.num_errors;
  d["errors"] = c.errors;
  d["exempt_triangles"] = c.exempt_triangles;
  d["min_angle"] = c.min_angle_deg;
  d["max_angle"] = c.max_angle_deg;
  d["area"] = c.area;
  return d;
}

}  // namespace gdmr::python
