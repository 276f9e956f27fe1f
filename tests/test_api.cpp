// The library API (src/engine/api): input from arrays and files, options, the Mesher's step and run modes, the
// arrays it returns, and that its errors are the CLI's (the CLI binary is run on the same bad files to compare).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "api/gdmr.h"
#include "file_records.h"

namespace gdmr {
namespace {

namespace fs = std::filesystem;

const std::string kAssets = GDMR_ASSETS_DIR;
const std::string kBad = std::string(GDMR_TEST_DATA_DIR) + "/bad";

// The unit square with a 0.2 x 0.2 square hole in the middle; outer segments marker 1, hole segments marker 2.
struct Plate {
  std::vector<double> vertices = {0, 0, 1, 0, 1, 1, 0, 1, 0.4, 0.4, 0.6, 0.4, 0.6, 0.6, 0.4, 0.6};
  std::vector<int64_t> segments = {0, 1, 1, 2, 2, 3, 3, 0, 4, 5, 5, 6, 6, 7, 7, 4};
  std::vector<int> markers = {1, 1, 1, 1, 2, 2, 2, 2};
  std::vector<double> holes = {0.5, 0.5};

  Pslg pslg() const {
    PslgArrays a;
    a.vertices = vertices;
    a.segments = segments;
    a.segment_markers = markers;
    a.holes = holes;
    return pslg_from_arrays(a);
  }
};

MeshOptions cpu_options(double min_angle, double max_area) {
  MeshOptions o;
  o.min_angle_deg = min_angle;
  o.max_area = max_area;
  o.backend = "cpu";
  return o;
}

double signed_area(const MeshArrays& m, size_t t) {
  const double* p[3];
  for (int i = 0; i < 3; ++i) p[i] = &m.vertices[2 * m.triangles[3 * t + i]];
  return 0.5 * ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]));
}

double smallest_angle_deg(const MeshArrays& m, size_t t) {
  double best = 180;
  for (int i = 0; i < 3; ++i) {
    const double* a = &m.vertices[2 * m.triangles[3 * t + i]];
    const double* b = &m.vertices[2 * m.triangles[3 * t + (i + 1) % 3]];
    const double* c = &m.vertices[2 * m.triangles[3 * t + (i + 2) % 3]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
    best = std::min(best, std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * 180 / M_PI);
  }
  return best;
}

TEST(Api, PlateFromArraysMeetsTheBoundsWithConsistentArrays) {
  const Plate plate;
  const MeshResult r = refine(plate.pslg(), cpu_options(30, 0.01));
  const MeshArrays& m = r.mesh;
  ASSERT_GT(m.num_triangles(), 50u);
  EXPECT_EQ(r.stats.refine.stop, StopReason::kConverged);
  EXPECT_TRUE(r.stats.bounds_met);
  EXPECT_EQ(r.stats.backend, "cpu");
  EXPECT_EQ(r.stats.triangles, m.num_triangles());
  EXPECT_EQ(m.num_input_vertices, 8u);
  for (size_t i = 0; i < plate.vertices.size(); ++i) EXPECT_EQ(m.vertices[i], plate.vertices[i]);  // input first

  double area = 0;
  for (size_t t = 0; t < m.num_triangles(); ++t) {
    const double a = signed_area(m, t);
    EXPECT_GT(a, 0) << "triangle " << t << " is not counter-clockwise";
    EXPECT_LE(a, 0.01 * (1 + 1e-12));
    EXPECT_GE(smallest_angle_deg(m, t), 30 - 1e-9) << "triangle " << t;
    area += a;
  }
  EXPECT_NEAR(area, 0.96, 1e-12);
  EXPECT_NEAR(r.stats.quality.total_area, 0.96, 1e-12);

  // Neighbour j lies opposite vertex j: it shares the other two vertices, and points back.
  for (size_t t = 0; t < m.num_triangles(); ++t)
    for (int j = 0; j < 3; ++j) {
      const int32_t u = m.neighbours[3 * t + j];
      if (u < 0) continue;
      const uint32_t a = m.triangles[3 * t + (j + 1) % 3], b = m.triangles[3 * t + (j + 2) % 3];
      const std::set<uint32_t> other(m.triangles.begin() + 3 * u, m.triangles.begin() + 3 * u + 3);
      EXPECT_TRUE(other.count(a) && other.count(b)) << "triangle " << t << " neighbour " << j;
      bool back = false;
      for (int k = 0; k < 3; ++k) back |= m.neighbours[3 * u + k] == static_cast<int32_t>(t);
      EXPECT_TRUE(back);
    }

  // Subsegments carry their segment's marker, and so do the Steiner points on them; boundary edges are subsegments.
  size_t boundary_edges = 0;
  for (int32_t n : m.neighbours) boundary_edges += n < 0;
  EXPECT_EQ(m.num_segments(), boundary_edges);
  EXPECT_EQ(m.num_segments(), r.stats.subsegments);
  for (size_t s = 0; s < m.num_segments(); ++s) {
    const int marker = m.segment_markers[s];
    ASSERT_TRUE(marker == 1 || marker == 2);
    for (int e = 0; e < 2; ++e) {
      const uint32_t v = m.segments[2 * s + e];
      if (v >= m.num_input_vertices) {
        EXPECT_EQ(m.vertex_markers[v], marker) << "Steiner point " << v;
      }
    }
  }
}

TEST(Api, SteppingGivesTheSameMeshAsRunningAndTheCallbackSeesEveryIteration) {
  const MeshOptions opt = cpu_options(30, -1);
  Mesher stepped(read_input(kAssets + "/key.poly"), opt);
  uint32_t steps = 0;
  while (stepped.step()) {
    ++steps;
    ASSERT_EQ(stepped.report().per_iteration.size(), steps);
    ASSERT_TRUE(check_mesh(stepped.mesh(), CheckOptions{}).ok) << "mesh after iteration " << steps;
  }
  EXPECT_TRUE(stepped.done());
  EXPECT_FALSE(stepped.step());

  Mesher ran(read_input(kAssets + "/key.poly"), opt);
  std::vector<uint32_t> seen;
  ran.run([&](const IterationStats& it) {
    seen.push_back(it.iteration);
    return true;
  });
  const RefineReport& rep = ran.report();
  ASSERT_EQ(seen.size(), rep.iterations);
  for (uint32_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i);
  // Every step() that returned true inserted points; the last call only found nothing left to do.
  EXPECT_EQ(rep.iterations, stepped.report().iterations);
  EXPECT_EQ(steps, rep.iterations);

  const MeshArrays a = stepped.arrays(), b = ran.arrays();
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.segments, b.segments);
  // The CLI's summary for the same run (docs/CLI.md): 99 triangles refined, 91 after the coarsening, 76 vertices.
  EXPECT_EQ(rep.per_iteration.back().triangles, 99u);
  EXPECT_EQ(rep.coarsen.triangles_before, 99u);
  EXPECT_EQ(a.num_triangles(), 91u);
  EXPECT_EQ(a.num_vertices(), 76u);
  EXPECT_EQ(stepped.report().coarsen.triangles_after, 91u);
  EXPECT_TRUE(ran.check().ok) << ran.check().summary();
}

TEST(Api, AProgressCallbackReturningFalseStopsTheRun) {
  Mesher m(read_input(kAssets + "/key.poly"), cpu_options(30, 0.05));
  int calls = 0;
  m.run([&](const IterationStats&) { return ++calls < 2; });
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(m.report().stop, StopReason::kAborted);
  const MeshStats s = m.stats();
  EXPECT_FALSE(s.bounds_met);
  // The bounds are not checked on a stopped run, everything else is.
  const CheckReport c = m.check();
  EXPECT_TRUE(c.ok) << c.summary();
}

TEST(Api, WithoutBoundsTheResultIsTheInitialTriangulation) {
  MeshOptions opt;
  opt.backend = "cpu";
  ASSERT_FALSE(opt.refines());
  Mesher m(Plate().pslg(), opt);
  EXPECT_FALSE(m.step());
  EXPECT_TRUE(m.done());
  const MeshStats s = m.stats();
  EXPECT_FALSE(s.refined);
  EXPECT_TRUE(s.bounds_met);
  EXPECT_EQ(s.refine.stop_message, "no refinement requested");
  EXPECT_EQ(s.steiner_points, 0u);
  EXPECT_EQ(m.arrays().num_triangles(), 8u);  // the square ring's CDT
}

TEST(Api, RegionsGiveAttributesAndTheirOwnAreaBounds) {
  // A 2 x 1 rectangle split by a vertical segment; the right half has attribute 7 and a tight area bound.
  const std::vector<double> v = {0, 0, 1, 0, 2, 0, 2, 1, 1, 1, 0, 1};
  const std::vector<int64_t> s = {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 0, 1, 4};
  const std::vector<double> regions = {0.5, 0.5, 3, -1, 1.5, 0.5, 7, 0.005};
  PslgArrays a;
  a.vertices = v;
  a.segments = s;
  a.regions = regions;
  MeshOptions opt = cpu_options(25, -1);
  opt.regional_areas = true;
  const MeshResult r = refine(pslg_from_arrays(a), opt);
  size_t left = 0, right = 0;
  for (size_t t = 0; t < r.mesh.num_triangles(); ++t) {
    const double attr = r.mesh.triangle_attributes[t];
    const double* p = &r.mesh.vertices[2 * r.mesh.triangles[3 * t]];
    if (attr == 7) {
      ++right;
      EXPECT_GE(p[0], 1.0);
      EXPECT_LE(signed_area(r.mesh, t), 0.005 * (1 + 1e-12));
    } else {
      ++left;
      EXPECT_EQ(attr, 3);
      EXPECT_LE(p[0], 1.0);
    }
  }
  EXPECT_GT(right, 200u);  // 0.5 / 0.005 = 100 at the very least
  EXPECT_GT(left, 0u);
  EXPECT_LT(left, right);
}

TEST(Api, APointSetWithoutSegmentsMeshesItsConvexHull) {
  const std::vector<double> v = {0, 0, 3, 0, 3, 2, 0, 2, 1, 1};
  PslgArrays a;
  a.vertices = v;
  const MeshResult r = refine(pslg_from_arrays(a), cpu_options(30, -1));
  EXPECT_NEAR(r.stats.quality.total_area, 6.0, 1e-12);
  EXPECT_GE(r.stats.quality.min_angle_deg, 30 - 1e-9);
}

std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(Api, BadArraysRaiseInputErrorsNamingTheItem) {
  const std::vector<double> odd = {0, 0, 1};
  PslgArrays a;
  a.vertices = odd;
  EXPECT_EQ(input_error_of([&] { pslg_from_arrays(a); }),
            "<input>: vertices has 3 numbers, not a multiple of 2 (x, y per vertex)");

  Plate plate;
  plate.segments[3] = 9;  // segment 1 ends at vertex 9 of 8
  EXPECT_EQ(input_error_of([&] { Mesher(plate.pslg(), cpu_options(30, -1)); }),
            "<input>: segment 1 has endpoint 9, but there are only 8 vertices");

  Plate negative;
  negative.segments[0] = -1;
  EXPECT_EQ(input_error_of([&] { negative.pslg(); }),
            "<input>: segment 0 has endpoint -1, which is no vertex id (ids count from 0)");

  Plate markers;
  markers.markers.pop_back();
  EXPECT_EQ(input_error_of([&] { markers.pslg(); }), "<input>: segment_markers has 7 entries for 8 segments");
}

TEST(Api, BadOptionsRaiseOptionErrorsInTheCliWords) {
  auto message = [](const MeshOptions& o) -> std::string {
    try {
      Mesher(Plate().pslg(), o);
    } catch (const OptionError& e) {
      return e.what();
    }
    return "(no OptionError)";
  };
  MeshOptions o = cpu_options(60, -1);
  EXPECT_EQ(message(o), "min_angle_deg 60: the minimum angle must be at least 0 and below 60 degrees");
  o = cpu_options(30, -1);
  o.mean_quality = 1.5;
  EXPECT_EQ(message(o), "mean_quality 1.5: the mean quality lies in (0, 1]");
  o = cpu_options(30, -1);
  o.backend = "gpu";
  EXPECT_EQ(message(o), "unknown backend 'gpu' (choose cpu, vulkan, cuda or auto)");
}

// Runs the CLI on `file` and returns its standard error.
std::string cli_stderr(const std::string& file) {
  const fs::path err = fs::temp_directory_path() / ("gdmr_api_cli_" + std::to_string(::getpid()));
  // --strict-segments: crossing.poly is refused (by default it is meshed, split at the crossing).
  const std::string cmd = "'" + std::string(GDMR_CLI_PATH) + "' -pq30 -NEP --strict-segments --backend cpu '" + file + "' 2>'" +
                          err.string() + "' >/dev/null";
  const int rc = std::system(cmd.c_str());
  EXPECT_TRUE(rc != -1 && WIFEXITED(rc) && WEXITSTATUS(rc) == 1) << cmd;
  std::string text = testing_files::slurp(err.string());
  fs::remove(err);
  return text;
}

TEST(Api, FileErrorsAreTheCliMessages) {
  // Reader errors (syntax, a missing .node beside the .poly) and validation errors (range, crossing, overlap).
  for (const char* name : {"endpoint_out_of_range.poly", "crossing.poly", "overlap.poly", "not_a_number.node",
                           "missing_node_beside.poly"}) {
    const std::string file = kBad + "/" + name;
    MeshOptions strict = cpu_options(30, -1);
    strict.strict_segments = true;
    const std::string api = input_error_of([&] { Mesher(read_input(file), strict); });
    EXPECT_EQ("gdmr: " + api + "\n", cli_stderr(file)) << name;
  }
}

#ifdef GDMR_HAVE_VULKAN
TEST(Api, VulkanSteppedMatchesCpu) {
  MeshOptions opt = cpu_options(30, -1);
  opt.backend = "vulkan";
  std::unique_ptr<Mesher> gpu;
  try {
    gpu = std::make_unique<Mesher>(read_input(kAssets + "/key.poly"), opt);
  } catch (const OptionError& e) {
    GTEST_SKIP() << e.what();
  }
  // A mid-run download must not disturb the device's mesh.
  ASSERT_TRUE(gpu->step());
  EXPECT_TRUE(check_mesh(gpu->mesh(), CheckOptions{}).ok);
  gpu->run();
  const MeshResult cpu = refine(read_input(kAssets + "/key.poly"), cpu_options(30, -1));
  const MeshArrays g = gpu->arrays();
  EXPECT_EQ(g.vertices, cpu.mesh.vertices);
  EXPECT_EQ(g.triangles, cpu.mesh.triangles);
  EXPECT_EQ(g.neighbours, cpu.mesh.neighbours);
}
#endif

}  // namespace
}  // namespace gdmr
