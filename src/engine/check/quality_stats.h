// Mesh quality statistics in the spirit of Triangle's -V "Mesh quality statistics" block: extremes of area,
// edge length, angles and shape, plus histograms of angles and aspect ratios. Used by the CLI's report, the
// viewer's legend and the benchmarks.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "../core/mesh.h"

namespace gdmr {

// Upper bin limits of the aspect-ratio histogram (Triangle's table; the last bin is open-ended). Aspect ratio is
// the longest edge over the shortest altitude, 2/sqrt(3) = 1.1547 for an equilateral triangle.
inline constexpr std::array<double, 16> kAspectBinUpper = {1.5, 2,   2.5,  3,     4,      6,   10,  15,
                                                           25,  50,  100, 300, 1000, 10000, 1e5, 0};

struct QualityStats {
  uint64_t triangles = 0;  // triangles measured (those whose vertex ids are all valid)
  double min_angle_deg = 0, max_angle_deg = 0;
  double mean_quality = 0, min_quality = 0;  // TriangleShape::quality: 4 sqrt(3) A / sum l^2
  double max_radius_edge = 0;                // circumradius / shortest edge (infinite for a degenerate triangle)
  double min_area = 0, max_area = 0, total_area = 0;  // signed areas (a clockwise triangle counts negative)
  double shortest_edge = 0, longest_edge = 0;
  double shortest_altitude = 0, max_aspect_ratio = 0;  // aspect = longest edge / shortest altitude
  std::array<uint64_t, 18> angle_histogram{};      // all three angles of every triangle, bins 0-10, ..., 170-180
  std::array<uint64_t, 18> min_angle_histogram{};  // the smallest angle of each triangle, same bins
  std::array<uint64_t, 16> aspect_histogram{};     // bins per kAspectBinUpper
};

// threads: workers for meshes of at least parallel_min_triangles triangles (0: std::thread::hardware_concurrency()).
// The result does not depend on the thread count: fixed chunks, merged in order (check/parallel_chunks.h).
QualityStats quality_stats(const Mesh& m, unsigned threads = 0, size_t parallel_min_triangles = 100000);

// Which 10-degree bin an angle falls in (0..17). Angles come from acos and carry ~1e-13 degrees of rounding, so a
// nudge of 1e-9 degrees keeps an angle that is 60 degrees in exact arithmetic in the 60-70 bin.
int angle_bin(double deg);

// A multi-line text block: extremes, then the aspect-ratio, angle and smallest-angle histograms as two-column
// tables like Triangle's.
std::string format_quality_stats(const QualityStats& s);

}  // namespace gdmr
