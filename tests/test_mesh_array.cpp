// MeshArray (core/no_init_allocator.h): the mesh arrays' std::vector whose value-less resize leaves plain elements
// for the GPU fetch to overwrite. What every other user relies on: elements constructed with a value keep it,
// a resize keeps the old elements, resize(n, 0) and Mesh::resize_triangles / resize_vertices zero the new ones,
// and a type that is not plain still gets its default constructor.
#include <gtest/gtest.h>

#include <string>

#include "core/mesh.h"
#include "core/no_init_allocator.h"

namespace gdmr {
namespace {

TEST(MeshArray, KeepsValuesAndZeroFillsWhereAsked) {
  MeshArray<uint32_t> a = {7, 8, 9};
  a.push_back(10);
  a.insert(a.end(), {11, 12});
  a.resize(8, 0);
  EXPECT_EQ(a, (MeshArray<uint32_t>{7, 8, 9, 10, 11, 12, 0, 0}));
  a.resize(3);  // shrinking: the first elements stay
  EXPECT_EQ(a, (MeshArray<uint32_t>{7, 8, 9}));
  a.resize(1000);  // growing without a value: size and the old elements, the rest for a writer to fill
  ASSERT_EQ(a.size(), 1000u);
  EXPECT_EQ(a[0], 7u);
  EXPECT_EQ(a[2], 9u);
  a.assign(5, 3u);
  EXPECT_EQ(a, (MeshArray<uint32_t>(5, 3u)));
}

TEST(MeshArray, MeshResizesZeroTheNewEntries) {
  Mesh m;
  m.add_triangle(0, 1, 2, 4);
  m.tri_n = {5, 6, 7};
  m.resize_triangles(3);
  EXPECT_EQ(m.tri_v, (MeshArray<uint32_t>{0, 1, 2, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(m.tri_n, (MeshArray<uint32_t>{5, 6, 7, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(m.tri_seg, (MeshArray<uint32_t>{GDMR_NONE, GDMR_NONE, GDMR_NONE, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(m.tri_region, (MeshArray<uint32_t>{4, 0, 0}));
  m.points.push_back({1.5, -2.5});
  m.vert_kind.push_back(GDMR_VERT_INPUT);
  m.resize_vertices(3);
  ASSERT_EQ(m.num_vertices(), 3u);
  EXPECT_EQ(m.points[0].x, 1.5);
  EXPECT_EQ(m.points[0].y, -2.5);
  for (uint32_t v = 1; v < 3; ++v) {
    EXPECT_EQ(m.points[v].x, 0.0);
    EXPECT_EQ(m.points[v].y, 0.0);
    EXPECT_EQ(m.vert_kind[v], 0u);
  }
}

TEST(MeshArray, OtherTypesAreDefaultConstructed) {
  std::vector<std::string, NoInitAllocator<std::string>> s(2);
  s.resize(4);
  for (const std::string& x : s) EXPECT_TRUE(x.empty());
  s[3] = "kept";
  s.resize(5);
  EXPECT_EQ(s[3], "kept");
}

}  // namespace
}  // namespace gdmr
