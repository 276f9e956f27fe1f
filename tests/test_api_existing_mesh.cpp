// Refining an existing mesh through the library (api/input.h existing_mesh_from_arrays, Mesher(MeshSource)): the
// arrays give the very mesh that the files do (read_existing_mesh, the CLI's -r), per-triangle bounds included,
// and bad arrays are InputErrors that name the array and the item.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "api/gdmr.h"
#include "io/triangle_writer.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;

// A first run: the unit square with a square hole, -pq20a0.01 on the CPU backend.
struct FirstRun {
  std::vector<double> vertices = {0, 0, 1, 0, 1, 1, 0, 1, 0.4, 0.4, 0.6, 0.4, 0.6, 0.6, 0.4, 0.6};
  std::vector<int64_t> segments = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4};
  std::vector<int> markers = {3, 1, 1, 1, 2, 2, 2, 2};
  std::vector<double> holes = {0.5, 0.5};
  MeshArrays mesh;
  Mesh raw;
  Pslg input;

  FirstRun() {
    PslgArrays a;
    a.vertices = vertices;
    a.segments = segments;
    a.segment_markers = markers;
    a.holes = holes;
    MeshOptions o;
    o.min_angle_deg = 20;
    o.max_area = 0.01;
    o.backend = "cpu";
    Mesher m(pslg_from_arrays(a), o);
    m.run();
    mesh = m.arrays();
    raw = m.mesh();
    input = m.input();
  }
};

MeshOptions refine_options(bool per_triangle) {
  MeshOptions o;
  o.min_angle_deg = 30;
  o.regional_areas = per_triangle;
  o.backend = "cpu";
  return o;
}

// The first run's mesh as -r's arrays (segments: its subsegments, as its .poly lists them).
struct Arrays {
  std::vector<double> vertices;
  std::vector<int> vertex_markers, segment_markers;
  std::vector<int64_t> triangles, segments;
  std::vector<double> holes, bounds;

  explicit Arrays(const FirstRun& f) : vertices(f.mesh.vertices), vertex_markers(f.mesh.vertex_markers),
      segment_markers(f.mesh.segment_markers), triangles(f.mesh.triangles.begin(), f.mesh.triangles.end()),
      segments(f.mesh.segments.begin(), f.mesh.segments.end()), holes(f.holes) {
    for (size_t t = 0; t < f.mesh.num_triangles(); ++t) bounds.push_back(t % 3 == 0 ? 0.002 : t % 3 == 1 ? 0 : 0.006);
  }
  ExistingMeshArrays view() const {
    ExistingMeshArrays a;
    a.pslg.vertices = vertices;
    a.pslg.vertex_markers = vertex_markers;
    a.pslg.segments = segments;
    a.pslg.segment_markers = segment_markers;
    a.pslg.holes = holes;
    a.triangles = triangles;
    a.triangle_max_area = bounds;
    return a;
  }
};

TEST(ApiExistingMesh, ArraysGiveTheMeshTheFilesGive) {
  const FirstRun first;
  const Arrays arrays(first);
  struct TempDir {
    fs::path path = fs::temp_directory_path() / ("gdmr_api_existing_" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
  } dir;
  const std::string base = (dir.path / "plate.1").string();
  write_triangle_files(base, first.raw, first.input, TriangleOutputOptions{});  // numbered like the input: from 0
  {
    std::ofstream area(base + ".area");
    area << arrays.bounds.size() << "\n";
    for (size_t t = 0; t < arrays.bounds.size(); ++t)
      area << t + first.input.first_index << " " << arrays.bounds[t] << "\n";
  }
  Mesher from_files(MeshSource::from_existing_mesh(ExistingMeshFiles{base + ".node", base + ".ele", base + ".poly",
                                                                     base + ".area"}),
                    refine_options(true));
  from_files.run();
  Mesher from_arrays(MeshSource::from_existing_mesh(existing_mesh_from_arrays(arrays.view())), refine_options(true));
  from_arrays.run();

  const MeshArrays a = from_files.arrays(), b = from_arrays.arrays();
  EXPECT_GT(a.num_triangles(), first.mesh.num_triangles());
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.segments, b.segments);
  EXPECT_EQ(a.segment_markers, b.segment_markers);
  EXPECT_EQ(a.vertex_markers, b.vertex_markers);
  // The checker tests each triangle's bound (its area region), the angle bound and the domain's area.
  const CheckReport chk = from_arrays.check();
  EXPECT_TRUE(chk.ok) << chk.summary();
  EXPECT_TRUE(from_arrays.stats().bounds_met);
  EXPECT_NEAR(from_arrays.stats().quality.total_area, 0.96, 1e-12);
}

TEST(ApiExistingMesh, WithoutSegmentsTheBoundaryEdgesAreTheSegments) {
  const FirstRun first;
  Arrays arrays(first);
  arrays.segments.clear();
  arrays.segment_markers.clear();
  arrays.holes.clear();
  arrays.bounds.clear();
  Mesher m(MeshSource::from_existing_mesh(existing_mesh_from_arrays(arrays.view())), refine_options(false));
  m.run();
  EXPECT_TRUE(m.check().ok) << m.check().summary();
  EXPECT_GE(m.stats().quality.min_angle_deg, 30 - 1e-9);
  EXPECT_NEAR(m.stats().quality.total_area, 0.96, 1e-12);  // the hole stays a hole: its edges are boundary edges
}

std::string error_of(const ExistingMeshArrays& a) {
  try {
    existing_mesh_from_arrays(a);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ApiExistingMesh, BadArraysNameTheArrayAndTheItem) {
  const FirstRun first;
  const size_t nt = first.mesh.num_triangles(), nv = first.mesh.num_vertices();
  {
    Arrays a(first);
    a.bounds.pop_back();
    EXPECT_EQ(error_of(a.view()), "<input>: triangle_max_area has " + std::to_string(nt - 1) + " entries for " +
                                      std::to_string(nt) + " triangles");
  }
  {
    Arrays a(first);
    a.triangles.pop_back();
    EXPECT_EQ(error_of(a.view()), "<input>: triangles has " + std::to_string(3 * nt - 1) +
                                      " ids, not a multiple of 3 (a, b, c per triangle)");
  }
  {
    Arrays a(first);
    a.triangles[7] = static_cast<int64_t>(nv);
    EXPECT_EQ(error_of(a.view()), "<input>: triangle 2 has vertex " + std::to_string(nv) + ", which is no vertex id (" +
                                      std::to_string(nv) + " vertices, ids count from 0)");
  }
  {
    Arrays a(first);
    a.triangles[4] = a.triangles[3];
    EXPECT_NE(error_of(a.view()).find("<input>: triangle 1 (vertices "), std::string::npos);
    EXPECT_NE(error_of(a.view()).find(") repeats a vertex"), std::string::npos);
  }
  {
    Arrays a(first);
    a.segments[1] = -1;
    EXPECT_NE(error_of(a.view()).find("segment 0 has endpoint -1, which is no vertex id"), std::string::npos);
  }
  {
    Arrays a(first);
    a.bounds[5] = std::nan("");
    EXPECT_EQ(error_of(a.view()), "<input>: triangle_max_area of triangle 5 is not a number");
  }
  {
    Arrays a(first);
    a.segments = {0, 5};  // not an edge: found when the mesh is prepared
    a.segment_markers = {1};
    EXPECT_THROW(Mesher(MeshSource::from_existing_mesh(existing_mesh_from_arrays(a.view())), refine_options(false)),
                 InputError);
  }
}

}  // namespace
}  // namespace gdmr
