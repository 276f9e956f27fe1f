// Each Vulkan pass against its serial reference on the same mesh: candidates (points, kinds, locations,
// priorities, footprints), the census, insertion (bit-identical arrays: both backends allocate slots in the same
// order) and flipping (the same Delaunay triangulation).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <tuple>

#include "core/geometry.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "refine/mis.h"
#include "triangulate/initial_triangulation.h"
#include "vk_test_support.h"

namespace gdmr {
namespace {

struct Case {
  const char* asset;
  double angle, area;
  int warmup_iterations;  // serial iterations before the passes are compared (an intermediate mesh)
};

// A mesh part-way through refinement, made by the serial reference.
Mesh intermediate_mesh(const Case& c, RefineOptions& opt) {
  Pslg p = read_pslg(std::string(GDMR_ASSETS_DIR) + "/" + c.asset);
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

using Key = std::tuple<uint32_t, uint32_t>;  // (kind, source)
std::map<Key, const Candidate*> by_key(const CandidateSet& s) {
  std::map<Key, const Candidate*> m;
  for (const Candidate& c : s.cands) m[{c.kind, c.source}] = &c;
  return m;
}
std::vector<uint32_t> footprint_of(const CandidateSet& s, const Candidate& c) {
  return {s.footprint.begin() + c.fp_begin, s.footprint.begin() + c.fp_begin + c.fp_count};
}

// Same candidates, same points and locations; footprints equal (the reference's cavity is unbounded: compare
// only those that fit the GPU's bound).
void expect_same_candidates(const CandidateSet& cpu, const CandidateSet& gpu) {
  ASSERT_EQ(cpu.cands.size(), gpu.cands.size());
  auto a = by_key(cpu), b = by_key(gpu);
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
    if (c->fp_count <= GDMR_MAX_FOOTPRINT) EXPECT_EQ(footprint_of(cpu, *c), footprint_of(gpu, g));
  }
}

std::set<std::array<uint32_t, 3>> triangle_set(const Mesh& m) {
  std::set<std::array<uint32_t, 3>> s;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    std::array<uint32_t, 3> v{m.v(t, 0), m.v(t, 1), m.v(t, 2)};
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());  // keep orientation, canonical start
    s.insert(v);
  }
  return s;
}

class VkPasses : public ::testing::TestWithParam<Case> {};

TEST_P(VkPasses, MatchSerialReference) {
  GDMR_REQUIRE_VULKAN(gpu);
  RefineOptions opt;
  Mesh start = intermediate_mesh(GetParam(), opt);
  Mesh on_cpu = start, on_gpu = start;
  auto cpu = make_cpu_backend();
  cpu->load(on_cpu, opt);
  gpu->load(on_gpu, opt);

  EXPECT_EQ(cpu->census().poor, gpu->census().poor);
  // Pass 1: encroached subsegments (on a mid-refinement mesh there usually are some; run to a mesh that has none
  // and the comparison is still meaningful: both empty).
  CandidateSet sc, sg;
  cpu->classify_segments(sc);
  gpu->classify_segments(sg);
  expect_same_candidates(sc, sg);
  // Pass 2: poor triangles.
  CandidateSet tc, tg;
  const TriangleCensus cc = cpu->classify_triangles(tc), cg = gpu->classify_triangles(tg);
  EXPECT_EQ(cc.poor, cg.poor);
  EXPECT_EQ(cc.exempt, cg.exempt);
  EXPECT_EQ(cc.rejected, cg.rejected);
  EXPECT_NEAR(cc.mean_quality, cg.mean_quality, 1e-6);
  EXPECT_NEAR(cc.worst_ratio, cg.worst_ratio, 1e-6 * cc.worst_ratio);
  ASSERT_GT(tc.cands.size(), 0u) << "the case should leave poor triangles to compare";
  expect_same_candidates(tc, tg);

  // Pass 3: the host MIS picks the same winners from both sets (its order is total); insert them.
  HostMis mis_c, mis_g;
  std::vector<uint32_t> wc = mis_c.select(tc, cpu->num_triangles()), wg = mis_g.select(tg, gpu->num_triangles());
  ASSERT_EQ(wc.size(), wg.size());
  for (size_t i = 0; i < wc.size(); ++i) EXPECT_EQ(tc.cands[wc[i]].source, tg.cands[wg[i]].source);
  cpu->insert(tc, wc);
  gpu->insert(tg, wg);
  Mesh inserted;
  gpu->fetch(inserted);
  EXPECT_EQ(on_cpu.tri_v, inserted.tri_v);
  EXPECT_EQ(on_cpu.tri_n, inserted.tri_n);
  EXPECT_EQ(on_cpu.tri_seg, inserted.tri_seg);
  EXPECT_EQ(on_cpu.tri_region, inserted.tri_region);
  EXPECT_EQ(on_cpu.vert_kind, inserted.vert_kind);
  ASSERT_EQ(on_cpu.points.size(), inserted.points.size());
  for (size_t i = 0; i < on_cpu.points.size(); ++i) ASSERT_TRUE(on_cpu.points[i] == inserted.points[i]) << i;

  // Pass 4: flips until Delaunay. Serial Lawson and parallel rounds flip in different orders; in general
  // position both reach the unique constrained Delaunay triangulation.
  const uint64_t fc = cpu->flip(), fg = gpu->flip();
  EXPECT_GT(fc, 0u);
  EXPECT_GT(fg, 0u);
  Mesh flipped;
  gpu->fetch(flipped);
  EXPECT_EQ(triangle_set(on_cpu), triangle_set(flipped));
}

INSTANTIATE_TEST_SUITE_P(Assets, VkPasses,
                         ::testing::Values(Case{"key.poly", 30, -1, 3}, Case{"lake_superior_coarse.poly", 30, 20, 4},
                                           Case{"plate_with_hole.poly", 33, 0.01, 5},
                                           Case{"small_angles.poly", 25, 0.5, 6}, Case{"airfoil.poly", 30, 0.01, 2}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.asset;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace gdmr
