// The device-side MIS (--mis device, refine/mis.h ClaimMis): the claim rule itself on the host reference, the GPU
// claim passes against it on the same candidates, and whole refinements with it on every backend (checker,
// determinism, the same mesh everywhere).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "core/geometry.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "refine/mis.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

Pslg load(const std::string& name) {
  Pslg p = read_pslg(std::string(GDMR_ASSETS_DIR) + "/" + name + ".poly");
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  return p;
}

// A contested candidate set: refine for a dozen iterations on `backend`, then classify once more (the backend keeps
// the mesh loaded after the run).
CandidateSet first_candidates(Mesh& mesh, Backend& backend, RefineOptions& opt) {
  opt.quality = true;
  opt.min_angle_deg = 30;
  opt.max_iterations = 12;
  Refiner r(backend, mesh, opt);
  r.run();
  CandidateSet set;
  backend.classify_segments(set);
  if (set.cands.empty()) backend.classify_triangles(set);
  return set;
}

TEST(ClaimMis, WinnersAreIndependentInTriangleOrderAndEveryLoserLostToAHigherKey) {
  Pslg p = load("lake_superior_coarse");
  InitialTriangulation init = triangulate(p, {});
  auto cpu = make_cpu_backend();
  RefineOptions opt;
  opt.max_area = 2;  // enough candidates for a real contest
  CandidateSet set = first_candidates(init.mesh, *cpu, opt);
  ASSERT_GT(set.cands.size(), 200u);
  ClaimMis mis;
  const std::vector<uint32_t> w = mis.select(set, init.mesh.num_triangles());
  ASSERT_FALSE(w.empty());
  std::vector<uint64_t> owner(init.mesh.num_triangles(), 0);
  std::set<uint32_t> won(w.begin(), w.end());
  for (size_t k = 0; k < w.size(); ++k) {
    // Ordered by their first footprint triangle (the order every backend allocates slots in).
    if (k) {
      EXPECT_LT(set.footprint[set.cands[w[k - 1]].fp_begin], set.footprint[set.cands[w[k]].fp_begin]);
    }
    const Candidate& c = set.cands[w[k]];
    for (uint32_t i = 0; i < c.fp_count; ++i) {
      EXPECT_EQ(owner[set.footprint[c.fp_begin + i]], 0u) << "two winners share triangle " << set.footprint[c.fp_begin + i];
      owner[set.footprint[c.fp_begin + i]] = 1;
    }
  }
  // A loser shares a triangle with some candidate of a larger key (that is what made it lose).
  for (uint32_t c = 0; c < set.cands.size(); ++c) {
    if (won.count(c)) continue;
    const uint64_t key = ClaimMis::claim_key(set.cands[c]);
    bool beaten = false;
    for (uint32_t d = 0; d < set.cands.size() && !beaten; ++d) {
      if (ClaimMis::claim_key(set.cands[d]) <= key) continue;
      for (uint32_t i = 0; i < set.cands[c].fp_count && !beaten; ++i)
        for (uint32_t j = 0; j < set.cands[d].fp_count && !beaten; ++j)
          beaten = set.footprint[set.cands[c].fp_begin + i] == set.footprint[set.cands[d].fp_begin + j];
    }
    EXPECT_TRUE(beaten) << "candidate " << c << " lost without a higher-key rival";
  }
  // Keys order like the host MIS: splits first, then larger priority.
  Candidate split, poor;
  split.kind = GDMR_CAND_SPLIT_SEGMENT;
  split.priority = 1e-9;
  poor.kind = GDMR_CAND_CIRCUMCENTER;
  poor.priority = 1e9;
  EXPECT_GT(ClaimMis::claim_key(split), ClaimMis::claim_key(poor));
  Candidate worse = poor;
  worse.priority = 2e9;
  EXPECT_GT(ClaimMis::claim_key(worse), ClaimMis::claim_key(poor));
}

class DeviceMis : public ::testing::TestWithParam<std::string> {};

// The GPU claim passes pick exactly the reference's winners, in the same order, on the same candidates.
TEST_P(DeviceMis, ClaimPassesMatchTheReference) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  if (GetParam() == "cpu") GTEST_SKIP() << "the serial reference has no device passes (the driver runs ClaimMis)";
  Pslg p = load("lake_superior_coarse");
  InitialTriangulation init = triangulate(p, {});
  BackendHandle gpu = make_test_backend(GetParam());
  RefineOptions opt;
  opt.max_area = 2;
  Mesh mesh = init.mesh;
  CandidateSet set = first_candidates(mesh, *gpu, opt);
  ASSERT_GT(set.cands.size(), 200u);
  std::vector<uint32_t> got;
  ASSERT_TRUE(gpu->select_on_device(set, got));
  ClaimMis mis;
  EXPECT_EQ(got, mis.select(set, gpu->num_triangles()));
}

// Whole refinements in device-MIS mode: valid, bounded, deterministic, and the same mesh on every backend.
TEST_P(DeviceMis, RefinesToTheSameCheckedMeshEverywhere) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  for (const char* name : {"key", "small_angles", "lake_superior_coarse"}) {
    Pslg p = load(name);
    InitialTriangulation init = triangulate(p, {});
    RefineOptions opt;
    opt.quality = true;
    opt.min_angle_deg = 30;
    opt.device_mis = true;
    Mesh a = init.mesh, b = init.mesh, ref = init.mesh;
    const RefineReport r = refine_on(GetParam(), a, opt);
    EXPECT_EQ(r.stop, StopReason::kConverged) << name;
    const CheckReport cr = check_mesh(a, converged_checks(p, init, opt));
    EXPECT_TRUE(cr.ok) << name << ": " << cr.summary();
    refine_on(GetParam(), b, opt);
    EXPECT_EQ(a.tri_v, b.tri_v) << name << ": not deterministic";
    refine_on("cpu", ref, opt);
    EXPECT_EQ(a.tri_v, ref.tri_v) << name << ": differs from the serial reference";
    EXPECT_TRUE(a.points.size() == ref.points.size() && std::equal(a.points.begin(), a.points.end(), ref.points.begin()))
        << name;
  }
}

// The CLI switch: --mis device refines and checks; a bad mode is a usage error (exit 2).
TEST(DeviceMisCli, SwitchReachesTheDriver) {
  const std::string gdmr = std::string("'") + GDMR_CLI_PATH + "' ";
  const std::string out = ::testing::TempDir() + "gdmr_dmis_key";
  const std::string run = gdmr + "-pq30 -Q --check --backend cpu --mis device --output '" + out + "' '" +
                          GDMR_ASSETS_DIR + "/key.poly'";
  EXPECT_EQ(std::system(run.c_str()), 0);
  EXPECT_NE(std::system((gdmr + "-pq30 -Q --mis greedy '" + GDMR_ASSETS_DIR + "/key.poly' 2>/dev/null").c_str()), 0);
}

INSTANTIATE_TEST_SUITE_P(Backends, DeviceMis, ::testing::ValuesIn(test_backends()), backend_param_name);

}  // namespace
}  // namespace gdmr
