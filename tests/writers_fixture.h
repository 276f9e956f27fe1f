// Shared by the writer tests: the temp-dir fixture and small hand-built meshes.
#pragma once
#include <gtest/gtest.h>

#include "file_records.h"
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/adjacency.h"
#include "core/error.h"
#include "core/geometry.h"
#include "io/mesh_reader.h"
#include "io/stats_json.h"
#include "io/svg_writer.h"
#include "io/triangle_writer.h"
#include "io/vtu_writer.h"

namespace gdmr {
namespace {

// (In an unnamed namespace on purpose: every test file gets its own copy; unused helpers are fine.)
#pragma GCC diagnostic ignored "-Wunused-function"

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class WritersTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("gdmr_writers_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::string slurp(const std::string& p) { return testing_files::slurp(p); }
std::vector<std::vector<std::string>> records(const std::string& p) { return testing_files::records(p); }

size_t count(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + needle.size())) ++n;
  return n;
}

// The unit square as two triangles, with segments on all four sides:
//   3 ---- 2      t0 = (0, 1, 2), t1 = (0, 2, 3); t0's edge 2 (2 -> 0) is t1's edge 0 (0 -> 2).
//   |  t1 /|
//   |   /  |      Triangle's neighbour j is opposite vertex j:
//   | / t0 |        t0: opposite 0 -> none, opposite 1 (edge 2-0) -> t1, opposite 2 -> none
//   0 ---- 1        t1: opposite 0 -> none, opposite 2 -> none... opposite 3 (edge 0-2) -> t0
struct Square {
  Mesh m;
  Pslg in;
  Square() {
    in.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    in.point_markers = {5, 6, 7, 8};
    in.num_point_attrs = 1;
    in.point_attrs = {{10}, {20}, {30}, {40}};
    in.segments = {{0, 1, 11}, {1, 2, 12}, {2, 3, 13}, {3, 0, 14}};
    in.holes = {{{5, 5}}};
    in.regions = {Region{{0.7, 0.2}, 3.5, 0.25}};
    in.has_segments_section = true;
    m.points.assign(in.points.begin(), in.points.end());
    m.vert_kind.assign(4, GDMR_VERT_INPUT);
    m.num_input_vertices = 4;
    m.segments = in.segments;
    m.regions = in.regions;
    m.add_triangle(0, 1, 2, 0);
    m.add_triangle(0, 2, 3, GDMR_NONE);
    // Linked by hand so the .neigh convention is checked against a known answer, not against link_neighbours.
    m.tri_n[3 * 0 + 2] = GDMR_EDGE_REF(1u, 0u);
    m.tri_n[3 * 1 + 0] = GDMR_EDGE_REF(0u, 2u);
    m.tri_seg = {0, 1, GDMR_NONE, GDMR_NONE, 2, 3};
  }
};

// An n x n grid of cells over an awkwardly placed rectangle (coordinates with no short decimal form), each cell
// cut into two triangles. The four corners are input vertices; the other boundary vertices are Steiner points on
// the side's segment; interior vertices are free. `skip_quadrant` leaves out the cells of the upper right
// quarter (an L-shaped domain; its boundary there has no segments). One unused vertex is appended at the end.
struct Grid {
  Mesh m;
  Pslg in;
  int n;
  double x0 = -3.14159265358979, y0 = 2.718281828459045, h = 0.1 / 3;
  uint32_t id(int i, int j) const { return ids.at({i, j}); }
  std::map<std::pair<int, int>, uint32_t> ids;

  explicit Grid(int n_, bool skip_quadrant = false) : n(n_) {
    auto P = [&](int i, int j) { return Vec2{x0 + i * h, y0 + j * h}; };
    in.points = {P(0, 0), P(n, 0), P(n, n), P(0, n)};
    in.point_markers = {1, 2, 3, 4};
    in.num_point_attrs = 1;
    in.point_attrs = {{0}, {8}, {16}, {24}};
    in.segments = {{0, 1, 21}, {1, 2, 22}, {2, 3, 23}, {3, 0, 24}};
    in.has_segments_section = true;
    m.points.assign(in.points.begin(), in.points.end());
    m.vert_kind.assign(4, GDMR_VERT_INPUT);
    m.num_input_vertices = 4;
    m.segments = in.segments;
    ids[{0, 0}] = 0, ids[{n, 0}] = 1, ids[{n, n}] = 2, ids[{0, n}] = 3;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        if (ids.count({i, j})) continue;
        uint32_t kind = GDMR_VERT_FREE;
        if (j == 0) kind = 0;
        else if (i == n) kind = 1;
        else if (j == n) kind = 2;
        else if (i == 0) kind = 3;
        ids[{i, j}] = m.num_vertices();
        m.points.push_back(P(i, j));
        m.vert_kind.push_back(kind);
      }
    auto skipped = [&](int i, int j) { return skip_quadrant && 2 * i >= n && 2 * j >= n; };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        if (skipped(i, j)) continue;
        m.add_triangle(id(i, j), id(i + 1, j), id(i + 1, j + 1), GDMR_NONE);
        m.add_triangle(id(i, j), id(i + 1, j + 1), id(i, j + 1), GDMR_NONE);
      }
    link_neighbours(m);
    // Boundary edges on the outer rectangle carry their side's segment.
    for (uint32_t t = 0; t < m.num_triangles(); ++t)
      for (uint32_t e = 0; e < 3; ++e) {
        const uint32_t a = m.tri_v[3 * t + e], b = m.tri_v[3 * t + (e + 1) % 3];
        const Vec2 pa = m.points[a], pb = m.points[b];
        if (m.tri_n[3 * t + e] != GDMR_NONE) continue;
        if (pa.y == y0 && pb.y == y0) m.tri_seg[3 * t + e] = 0;
        else if (pa.x == P(n, 0).x && pb.x == P(n, 0).x) m.tri_seg[3 * t + e] = 1;
        else if (pa.y == P(0, n).y && pb.y == P(0, n).y) m.tri_seg[3 * t + e] = 2;
        else if (pa.x == x0 && pb.x == x0) m.tri_seg[3 * t + e] = 3;
      }
    m.points.push_back({100, 100});  // unused (think: a point inside a hole)
    m.vert_kind.push_back(GDMR_VERT_FREE);
  }
};

}  // namespace
}  // namespace gdmr
