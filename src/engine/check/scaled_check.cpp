#include "check/scaled_check.h"

#include <string>

#include "refine/scaled_frame.h"
#include "refine/sizing_field.h"

namespace gdmr {

std::optional<CheckReport> check_mesh_in_frame(const Mesh& m, const CheckOptions& opt) {
  const ScaledFrame frame = ScaledFrame::for_points(m.points);
  if (frame.identity()) return std::nullopt;
  Mesh scaled = m;
  frame.to_frame(scaled);
  CheckOptions o = opt;
  SizingGrid sizing;
  frame.to_frame(o, sizing);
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
