// A machine-readable record of one run (counts, quality, timings, the per-iteration trace) for benchmark
// scripts and plots. The CLI writes it on request; nothing in the engine reads it back.
#pragma once
#include <string>

#include "../core/mesh.h"
#include "../core/refine_options.h"
#include "../core/refine_report.h"

namespace gdmr {

// Writes one JSON object:
//   "backend", "input", "stop" (to_string(StopReason)), "stop_message", "meets_bounds" (core/refine_report.h: false
//   when refinement stopped before every requested bound held), "options" {...},
//   "counts" {vertices, triangles, steiner_points (mesh vertices beyond the input), inserted (report's count),
//             input_vertices, input_segments, subsegments, exempt_triangles},
//   "quality" {min_angle_deg, max_angle_deg, mean_quality, min_quality,
//              min_angle_histogram: 6 counts of triangles whose smallest angle lies in [0,10), [10,20) ...
//              [50,60] degrees; histogram_bin_deg: 10},
//   "census" {initial, final} (the refiner's TriangleCensus),
//   "seconds" {read, triangulate, classify, select, insert, flip, refine, write},
//   "iterations", "per_iteration" [{iteration, segment_phase, candidates, winners, flips, triangles, poor,
//             worst_ratio, seconds_classify, seconds_select, seconds_insert, seconds_flip}, ...]
// Quality figures are measured on `m` itself. Non-finite numbers (a degenerate triangle, an empty mesh) are
// written as null so the file stays valid JSON. Throws InputError when the file cannot be written.
void write_stats_json(const std::string& path, const Mesh& m, const RefineReport& r, const RefineOptions& o,
                      const std::string& backend, const std::string& input_path, double seconds_read,
                      double seconds_triangulate, double seconds_write);

}  // namespace gdmr
