// Generators of degenerate PSLGs for tests/test_degenerate.cpp: lattices and regular polygons (many cocircular and
// collinear points), points on a circle, segments running through other vertices, nearly touching and nearly
// parallel segments, very thin domains, and any of them scaled by huge or tiny factors or moved far from the origin.
// Header-only (tests/CMakeLists.txt compiles only test_*.cpp); every generator is deterministic.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/pslg.h"

namespace gdmr::degenerate {

inline constexpr double kPi = 3.14159265358979323846;

// A PSLG from points and segments (0-based ids), every marker 0, as if read from a file named `name`.
inline Pslg make_pslg(const std::string& name, std::vector<Vec2> pts, std::vector<std::pair<uint32_t, uint32_t>> segs,
                      std::vector<Vec2> holes = {}) {
  Pslg p;
  p.source = name;
  p.points = std::move(pts);
  p.point_markers.assign(p.points.size(), 0);
  p.has_segments_section = true;
  for (auto [a, b] : segs) p.segments.push_back(Segment{a, b, 1});
  for (Vec2 h : holes) p.holes.push_back(Hole{h});
  return p;
}

// Segments closing the loop first, first + 1, ..., first + n - 1.
inline void add_loop(std::vector<std::pair<uint32_t, uint32_t>>& segs, uint32_t first, uint32_t n) {
  for (uint32_t i = 0; i < n; ++i) segs.emplace_back(first + i, first + (i + 1) % n);
}

// An n x n lattice of unit spacing, its boundary made of the segments between neighbouring boundary points: every
// interior point is cocircular with three others in every unit square, and whole rows are collinear.
inline Pslg lattice(int n) {
  std::vector<Vec2> pts;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) pts.push_back({double(i), double(j)});
  auto id = [n](int i, int j) { return static_cast<uint32_t>(j * n + i); };
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  for (int i = 0; i + 1 < n; ++i) {
    segs.emplace_back(id(i, 0), id(i + 1, 0));
    segs.emplace_back(id(n - 1, i), id(n - 1, i + 1));
    segs.emplace_back(id(i + 1, n - 1), id(i, n - 1));
    segs.emplace_back(id(0, i + 1), id(0, i));
  }
  return make_pslg("lattice " + std::to_string(n) + "x" + std::to_string(n), pts, segs);
}

// A regular m-gon of radius 1 (all its vertices on one circle), with its centre as a free vertex.
inline Pslg regular_polygon(int m) {
  std::vector<Vec2> pts;
  for (int i = 0; i < m; ++i) pts.push_back({std::cos(2 * kPi * i / m), std::sin(2 * kPi * i / m)});
  pts.push_back({0, 0});
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, static_cast<uint32_t>(m));
  return make_pslg("regular " + std::to_string(m) + "-gon with its centre", pts, segs);
}

// k free points on the unit circle, inside the square [-2, 2]^2, and a second ring of k rotated by half a step.
inline Pslg points_on_circles(int k) {
  std::vector<Vec2> pts = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
  for (int i = 0; i < k; ++i) pts.push_back({std::cos(2 * kPi * i / k), std::sin(2 * kPi * i / k)});
  for (int i = 0; i < k; ++i)
    pts.push_back({0.5 * std::cos(2 * kPi * (i + 0.5) / k), 0.5 * std::sin(2 * kPi * (i + 0.5) / k)});
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, 4);
  return make_pslg("two rings of " + std::to_string(k) + " points on circles", pts, segs);
}

// The square [0, 8]^2 with its diagonal as one segment that runs through 7 lattice vertices, plus a row of free
// points on the line y = 2 (collinear, not on any segment) and a segment along x = 6 through three of them.
inline Pslg segments_through_vertices() {
  std::vector<Vec2> pts = {{0, 0}, {8, 0}, {8, 8}, {0, 8}};
  for (int i = 1; i < 8; ++i) pts.push_back({double(i), double(i)});
  for (int i = 1; i < 8; ++i) pts.push_back({double(i), 2});  // (2, 2) duplicates a diagonal vertex
  pts.push_back({6, 0.5});
  pts.push_back({6, 7.5});
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, 4);
  segs.emplace_back(0, 2);  // the diagonal, through (1, 1) .. (7, 7)
  segs.emplace_back(static_cast<uint32_t>(pts.size() - 2), static_cast<uint32_t>(pts.size() - 1));  // x = 6
  return make_pslg("segments through vertices", pts, segs);
}

// A T that does not quite touch: segment (1, 1)-(3, 1) and a segment from (2, 1 + gap) upwards, in [0, 4]^2.
inline Pslg nearly_touching(double gap) {
  std::vector<Vec2> pts = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1}, {3, 1}, {2, 1 + gap}, {2, 3}};
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, 4);
  segs.emplace_back(4, 5);
  segs.emplace_back(6, 7);
  char buf[64];
  std::snprintf(buf, sizeof buf, "nearly touching segments (gap %g)", gap);
  return make_pslg(buf, pts, segs);
}

// Two parallel segments of length 2 a distance `gap` apart, slightly slanted, in [0, 4]^2.
inline Pslg nearly_parallel(double gap) {
  std::vector<Vec2> pts = {{0, 0}, {4, 0}, {4, 4}, {0, 4}, {1, 1.5}, {3, 1.7}, {1, 1.5 + gap}, {3, 1.7 + gap}};
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, 4);
  segs.emplace_back(4, 5);
  segs.emplace_back(6, 7);
  char buf[64];
  std::snprintf(buf, sizeof buf, "nearly parallel segments (gap %g)", gap);
  return make_pslg(buf, pts, segs);
}

// A rectangle `aspect` times longer than it is wide, and a thin slanted parallelogram with a thin hole.
inline Pslg thin_rectangle(double aspect) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "thin rectangle 1 x %g", 1 / aspect);
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, 4);
  return make_pslg(buf, {{0, 0}, {1, 0}, {1, 1 / aspect}, {0, 1 / aspect}}, segs);
}
inline Pslg thin_slanted_frame() {
  // Outer parallelogram 0.05 thick around an inner one 0.03 thick: walls 0.01 wide, 3 long.
  std::vector<Vec2> pts = {{0, 0}, {3, 1}, {3, 1.05}, {0, 0.05}, {0.1, 0.0433333333333333}, {2.9, 0.9766666666666667},
                           {2.9, 1.0066666666666667}, {0.1, 0.0733333333333333}};
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, 4);
  add_loop(segs, 4, 4);
  return make_pslg("thin slanted frame (walls 0.01 wide)", pts, segs, {{1.5, 0.525}});
}

// The shape every scale test meshes: a 3 x 2 rectangle with a rectangular hole, turned by `turn` radians about the
// origin (0: axis-aligned, so every split point is exact; otherwise split points round).
inline Pslg holed_rectangle(double turn = 0) {
  const Vec2 base[] = {{0, 0}, {3, 0}, {3, 2}, {0, 2}, {1, 0.5}, {2, 0.5}, {2, 1.5}, {1, 1.5}};
  const double c = std::cos(turn), s = std::sin(turn);
  std::vector<Vec2> pts;
  for (Vec2 p : base) pts.push_back({c * p.x - s * p.y, s * p.x + c * p.y});
  std::vector<std::pair<uint32_t, uint32_t>> segs;
  add_loop(segs, 0, 4);
  add_loop(segs, 4, 4);
  return make_pslg("holed rectangle", pts, segs, {{c * 1.5 - s * 1.0, s * 1.5 + c * 1.0}});
}

// p with every coordinate (vertices, holes, regions) mapped to offset + scale * x. With offset 0 and a power-of-two
// scale the result is exact.
inline Pslg transformed(const Pslg& in, double scale, Vec2 offset, const std::string& what) {
  Pslg p = in;
  auto f = [&](Vec2 v) { return Vec2{offset.x + scale * v.x, offset.y + scale * v.y}; };
  for (Vec2& v : p.points) v = f(v);
  for (Hole& h : p.holes) h.p = f(h.p);
  for (Region& r : p.regions) {
    r.p = f(r.p);
    if (r.max_area > 0) r.max_area *= scale * scale;
  }
  p.source = in.source + ", " + what;
  return p;
}

// The unit square's boundary plus the extra vertices, and segments among all of them (0-3 are the corners).
inline Pslg square_with(const std::vector<Vec2>& extra, const std::vector<std::pair<uint32_t, uint32_t>>& inner) {
  Pslg p;
  p.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  p.points.insert(p.points.end(), extra.begin(), extra.end());
  for (uint32_t i = 0; i < 4; ++i) p.segments.push_back({i, (i + 1) % 4, 1});
  for (auto [a, b] : inner) p.segments.push_back({a, b, 0});
  return p;
}

}  // namespace gdmr::degenerate
