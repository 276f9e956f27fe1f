// The adjacency builder (core/adjacency.h) on meshes built by hand: a structured grid's links, and the malformed
// inputs it must refuse with an exception rather than a wrong mesh.
#include <gtest/gtest.h>

#include <stdexcept>

#include "checker_fixtures.h"

namespace gdmr {
namespace {

using namespace checker_fixtures;

TEST(Adjacency, GridLinksAreSymmetricWith4nBoundaryEdges) {
  const int n = 6;
  Grid g = make_grid(n);
  const Mesh& m = g.mesh;
  uint32_t boundary = 0;
  for (uint32_t e = 0; e < m.tri_n.size(); ++e) {
    const uint32_t ref = GDMR_EDGE_REF(e / 3, e % 3);
    const uint32_t tw = m.tri_n[e];
    if (tw == GDMR_NONE) {
      ++boundary;
      continue;
    }
    EXPECT_EQ(m.twin(tw), ref) << "edge " << e;
    EXPECT_EQ(m.org(tw), m.dst(ref));
    EXPECT_EQ(m.dst(tw), m.org(ref));
  }
  EXPECT_EQ(boundary, 4u * n);
  // The diagonal of square (0, 0) links its two halves.
  const uint32_t d = find_edge(m, g.lower(0, 0), g.id(1, 1), g.id(0, 0));
  EXPECT_EQ(GDMR_EDGE_TRI(m.twin(d)), g.upper(0, 0));
}

Mesh bare_mesh(int num_points) {
  Mesh m;
  for (int k = 0; k < num_points; ++k) {
    m.points.push_back({double(k), double(k * k % 7)});
    m.vert_kind.push_back(GDMR_VERT_INPUT);
  }
  return m;
}

TEST(Adjacency, EdgeSharedByThreeTrianglesThrows) {
  Mesh m = bare_mesh(5);
  m.add_triangle(0, 1, 2, GDMR_NONE);
  m.add_triangle(1, 0, 3, GDMR_NONE);
  m.add_triangle(1, 0, 4, GDMR_NONE);
  EXPECT_THROW(link_neighbours(m), std::runtime_error);
}

TEST(Adjacency, InconsistentOrientationThrows) {
  Mesh m = bare_mesh(4);
  m.add_triangle(0, 1, 2, GDMR_NONE);
  m.add_triangle(0, 1, 3, GDMR_NONE);  // also runs 0 -> 1
  try {
    link_neighbours(m);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 1"), std::string::npos) << e.what();
  }
}

TEST(Adjacency, BadVertexIdsThrow) {
  Mesh m = bare_mesh(3);
  m.add_triangle(0, 1, 3, GDMR_NONE);
  EXPECT_THROW(link_neighbours(m), std::runtime_error);
  Mesh r = bare_mesh(3);
  r.add_triangle(0, 1, 1, GDMR_NONE);
  EXPECT_THROW(link_neighbours(r), std::runtime_error);
}

TEST(Adjacency, EmptyMeshAndSingleTriangle) {
  Mesh m;
  EXPECT_NO_THROW(link_neighbours(m));
  Mesh one = bare_mesh(3);
  one.add_triangle(0, 1, 2, GDMR_NONE);
  link_neighbours(one);
  for (uint32_t x : one.tri_n) EXPECT_EQ(x, GDMR_NONE);
}

// ---------------------------------------------------------------------------------------------------------------
// check_mesh: valid meshes


}  // namespace
}  // namespace gdmr
