#include "check/scaled_check.h"

#include <cmath>
#include <string>

#include "refine/scaled_frame.h"
#include "refine/sizing_field.h"

namespace gdmr {
namespace {

// The checker's options in the frame (refine/scaled_frame.h says which quantities carry a unit): the area bound,
// the expected total area and the sizing field (scaled into `sizing_storage`, which must outlive the options).
// CheckOptions::pslg is the caller's to replace by a scaled copy. Anything new with a length or area in
// CheckOptions must be scaled here.
void options_to_frame(const ScaledFrame& frame, CheckOptions& o, SizingGrid& sizing_storage) {
  if (frame.identity()) return;
  o.max_area = frame.bound_to_frame(o.max_area);
  if (o.sizing) {
    sizing_storage = o.sizing->scaled(std::ldexp(1.0, frame.exponent()));
    o.sizing = &sizing_storage;
  }
  // A domain of 1e300 has an area of 1e600: infinite in doubles, so there is no total to compare against.
  o.expected_area = std::isfinite(o.expected_area) ? frame.bound_to_frame(o.expected_area) : -1;
}

}  // namespace

std::optional<CheckReport> check_mesh_in_frame(const Mesh& m, const CheckOptions& opt) {
  const ScaledFrame frame = ScaledFrame::for_points(m.points);
  if (frame.identity()) return std::nullopt;
  Mesh scaled = m;
  frame.to_frame(scaled);
  CheckOptions o = opt;
  SizingGrid sizing;
  options_to_frame(frame, o, sizing);
  Pslg pslg;
  if (opt.pslg) {
    pslg = *opt.pslg;
    frame.to_frame(pslg);
    o.pslg = &pslg;
  }
  CheckReport r = check_mesh(scaled, o);  // the copy needs no frame: no recursion
  r.area = frame.area_to_input(r.area);
  r.min_area = frame.area_to_input(r.min_area);
  r.max_area_found = frame.area_to_input(r.max_area_found);
  if (!r.errors.empty())
    r.errors.insert(r.errors.begin(), "(coordinates below are scaled by 2^" + std::to_string(frame.exponent()) +
                                          ", exactly, to measure a mesh this far from 1)");
  return r;
}

std::optional<QualityStats> quality_stats_in_frame(const Mesh& m, unsigned threads, size_t parallel_min_triangles) {
  const ScaledFrame frame = ScaledFrame::for_points(m.points);
  if (frame.identity()) return std::nullopt;
  Mesh scaled = m;
  frame.to_frame(scaled);
  QualityStats s = quality_stats(scaled, threads, parallel_min_triangles);
  s.min_area = frame.area_to_input(s.min_area);
  s.max_area = frame.area_to_input(s.max_area);
  s.total_area = frame.area_to_input(s.total_area);
  s.shortest_edge = frame.length_to_input(s.shortest_edge);
  s.longest_edge = frame.length_to_input(s.longest_edge);
  s.shortest_altitude = frame.length_to_input(s.shortest_altitude);
  return s;
}

}  // namespace gdmr
