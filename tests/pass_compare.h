// Pass-by-pass comparison of a GPU backend with the serial reference, shared by the GPU backends' pass tests: on
// a mesh part-way through refinement, the same candidates (points, kinds, locations, priorities, footprints), the
// same census, bit-identical arrays after insertion (every backend allocates slots in the same order) and the same
// triangulation after flipping.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/geometry.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/backend.h"
#include "refine/driver.h"
#include "refine/mis.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {

struct PassCase {
  const char* asset;
  double angle, area;
  int warmup_iterations;  // serial iterations before the passes are compared (an intermediate mesh)
};

// The six intermediate meshes every GPU backend's passes are compared on (guitar at -q35: the star search of
// rules_math.h).
inline std::vector<PassCase> pass_cases() {
  return {PassCase{"key.poly", 30, -1, 3}, PassCase{"lake_superior_coarse.poly", 30, 20, 4},
          PassCase{"plate_with_hole.poly", 33, 0.01, 5}, PassCase{"small_angles.poly", 25, 0.5, 6},
          PassCase{"airfoil.poly", 30, 0.01, 2}, PassCase{"guitar.poly", 35, -1, 2}};
}
inline std::string pass_case_name(const ::testing::TestParamInfo<PassCase>& i) {
  const std::string n = i.param.asset;
  return n.substr(0, n.find('.'));
}

// The assets folder: $GDMR_ASSETS_DIR when set (a test binary run from another checkout, as on a GPU machine),
// else the source tree's.
inline std::string assets_dir() {
  const char* env = std::getenv("GDMR_ASSETS_DIR");
  return env && *env ? env : GDMR_ASSETS_DIR;
}

// A mesh part-way through refinement, made by the serial reference; `opt` is set to the case's options.
inline Mesh intermediate_mesh(const PassCase& c, RefineOptions& opt) {
  Pslg p = read_pslg(assets_dir() + "/" + c.asset);
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  InitialTriangulation init = triangulate(p, {});
  opt.quality = true;
  opt.min_angle_deg = c.angle;
  opt.max_area = c.area;
  opt.max_iterations = c.warmup_iterations;
  auto cpu = make_cpu_backend();
  Refiner r(*cpu, init.mesh, opt);
  r.run();
  opt.max_iterations = -1;
  return init.mesh;
}

using CandidateKey = std::tuple<uint32_t, uint32_t>;  // (kind, source): unique within a pass
inline std::map<CandidateKey, const Candidate*> candidates_by_key(const CandidateSet& s) {
  std::map<CandidateKey, const Candidate*> m;
  for (const Candidate& c : s.cands) m[{c.kind, c.source}] = &c;
  return m;
}
inline std::vector<uint32_t> footprint_of(const CandidateSet& s, const Candidate& c) {
  return {s.footprint.begin() + c.fp_begin, s.footprint.begin() + c.fp_begin + c.fp_count};
}

// Same candidates, same points and locations; footprints equal (the reference's cavity is unbounded: compare
// only those that fit the GPU's bound).
inline void expect_same_candidates(const CandidateSet& cpu, const CandidateSet& gpu) {
  ASSERT_EQ(cpu.cands.size(), gpu.cands.size());
  auto a = candidates_by_key(cpu), b = candidates_by_key(gpu);
  ASSERT_EQ(a.size(), b.size()) << "duplicate candidates";
  for (auto& [key, c] : a) {
    ASSERT_TRUE(b.count(key)) << "kind " << std::get<0>(key) << " source " << std::get<1>(key) << " missing on the GPU";
    const Candidate& g = *b[key];
    EXPECT_EQ(c->point.x, g.point.x);
    EXPECT_EQ(c->point.y, g.point.y);
    EXPECT_EQ(c->loc, g.loc);
    EXPECT_EQ(c->where, g.where);
    EXPECT_EQ(c->segment, g.segment);
    EXPECT_EQ(c->new_triangles, g.new_triangles);
    EXPECT_DOUBLE_EQ(c->priority, g.priority);
    if (c->fp_count <= GDMR_MAX_FOOTPRINT) {
      EXPECT_EQ(footprint_of(cpu, *c), footprint_of(gpu, g));
    }
  }
}

// The triangles as vertex triples, orientation kept, each starting at its smallest vertex id.
inline std::set<std::array<uint32_t, 3>> triangle_set(const Mesh& m) {
  std::set<std::array<uint32_t, 3>> s;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    std::array<uint32_t, 3> v{m.v(t, 0), m.v(t, 1), m.v(t, 2)};
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    s.insert(v);
  }
  return s;
}

inline void expect_same_arrays(const Mesh& want, const Mesh& got) {
  EXPECT_EQ(want.tri_v, got.tri_v);
  EXPECT_EQ(want.tri_n, got.tri_n);
  EXPECT_EQ(want.tri_seg, got.tri_seg);
  EXPECT_EQ(want.tri_region, got.tri_region);
  EXPECT_EQ(want.vert_kind, got.vert_kind);
  ASSERT_EQ(want.points.size(), got.points.size());
  for (size_t i = 0; i < want.points.size(); ++i) ASSERT_TRUE(want.points[i] == got.points[i]) << "point " << i;
}

// Every pass of `gpu` against the serial reference on the case's intermediate mesh. `gpu` is loaded afresh.
inline void expect_passes_match_reference(Backend& gpu, const PassCase& pc) {
  RefineOptions opt;
  Mesh start = intermediate_mesh(pc, opt);
  Mesh on_cpu = start, on_gpu = start;
  auto cpu = make_cpu_backend();
  cpu->load(on_cpu, opt);
  gpu.load(on_gpu, opt);

  EXPECT_EQ(cpu->census().poor, gpu.census().poor);
  // Pass 1: encroached subsegments (on a mid-refinement mesh there usually are some; when there are none the
  // comparison is still meaningful: both empty).
  CandidateSet sc, sg;
  cpu->classify_segments(sc);
  gpu.classify_segments(sg);
  ASSERT_NO_FATAL_FAILURE(expect_same_candidates(sc, sg)) << "classify_segments";
  // Pass 2: poor triangles.
  CandidateSet tc, tg;
  const TriangleCensus cc = cpu->classify_triangles(tc), cg = gpu.classify_triangles(tg);
  EXPECT_EQ(cc.poor, cg.poor);
  EXPECT_EQ(cc.exempt, cg.exempt);
  EXPECT_EQ(cc.rejected, cg.rejected);
  EXPECT_NEAR(cc.mean_quality, cg.mean_quality, 1e-6);
  EXPECT_NEAR(cc.worst_ratio, cg.worst_ratio, 1e-6 * cc.worst_ratio);
  ASSERT_GT(tc.cands.size(), 0u) << "the case should leave poor triangles to compare";
  ASSERT_NO_FATAL_FAILURE(expect_same_candidates(tc, tg)) << "classify_triangles";

  // Pass 3: the host MIS picks the same winners from both sets (its order is total); insert them.
  HostMis mis_c, mis_g;
  std::vector<uint32_t> wc = mis_c.select(tc, cpu->num_triangles()), wg = mis_g.select(tg, gpu.num_triangles());
  ASSERT_EQ(wc.size(), wg.size());
  for (size_t i = 0; i < wc.size(); ++i) EXPECT_EQ(tc.cands[wc[i]].source, tg.cands[wg[i]].source);
  cpu->insert(tc, wc);
  gpu.insert(tg, wg);
  EXPECT_EQ(cpu->num_triangles(), gpu.num_triangles());
  EXPECT_EQ(cpu->num_vertices(), gpu.num_vertices());
  Mesh inserted;
  gpu.fetch(inserted);
  ASSERT_NO_FATAL_FAILURE(expect_same_arrays(on_cpu, inserted)) << "after insert";

  // Pass 4: flips until Delaunay. Serial Lawson and parallel rounds flip in different orders; in general
  // position both reach the unique constrained Delaunay triangulation.
  const uint64_t fc = cpu->flip(), fg = gpu.flip();
  EXPECT_GT(fc, 0u);
  EXPECT_GT(fg, 0u);
  Mesh flipped;
  gpu.fetch(flipped);
  EXPECT_EQ(triangle_set(on_cpu), triangle_set(flipped));
}

}  // namespace gdmr
