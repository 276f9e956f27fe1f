// The GPU-resident loop's memory (refine/gpu_resident_host.h, refine/gpu_transfer.h, refine/gpu_fetch_ahead.h):
// buffers that must grow inside a batch, arrays presized for the size an area bound predicts, the mesh's upload and
// fetch through the staging slots, and the fetch readied while the loop runs. Each gives the serial reference's mesh
// (tests/resident_fixture.h); tests/test_resident_loop.cpp has the loop's refinement, stops and observer.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "resident_fixture.h"

namespace gdmr {
namespace {

using namespace resident_test;

class ResidentMemory : public ::testing::TestWithParam<std::string> {};

// 322 triangles to over 60 000 at batch 8: the buffers start at twice the initial mesh and a batch reserves 1.5x
// the mesh it starts from, so the device halts for room (GDMR_HALT_GROW) and the host re-runs the iteration.
TEST_P(ResidentMemory, BuffersGrowInsideABatch) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  const RefineOptions opt = device_mis(30, 2);  // batch 8, the default
  ASSERT_EQ(opt.resident_batch, 8u);
  const Input& in = input("lake_superior_coarse");
  const Outcome& ref = reference("lake_superior_coarse_q30_a2", "lake_superior_coarse", opt);
  const Outcome r = refine(GetParam(), "lake_superior_coarse", opt);
  ASSERT_GT(r.mesh.num_triangles(), 50000u);
  ASSERT_LT(in.init.mesh.num_triangles(), 1000u);
  // Halts for room cost submits beyond one per batch.
  EXPECT_GT(r.report.resident_submits, r.steps) << r.report.resident_submits << " submits in " << r.steps << " steps";
  const CheckReport cr = check_mesh(r.mesh, converged_checks(in.pslg, in.init, opt));
  EXPECT_TRUE(cr.ok) << cr.summary();
  expect_same_outcome(ref.report, r.report, "growth on " + GetParam());
  expect_same_mesh(ref.mesh, r.mesh, "growth on " + GetParam());
  expect_mode(r, true, "growth on " + GetParam());
}

// An area-bounded run reserves its arrays for the size it expects (refine/size_estimate.h) before the first batch
// (large runs only; GDMR_PRESIZE_MIN_TRIANGLES=0 takes this 60 000-triangle one): the same mesh, with fewer halts
// for room than growing as the mesh does.
TEST_P(ResidentMemory, PresizedArraysNeedFewerGrowthHalts) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  const RefineOptions opt = device_mis(30, 2);
  const Outcome& ref = reference("lake_superior_coarse_q30_a2", "lake_superior_coarse", opt);
  const Outcome grown = refine(GetParam(), "lake_superior_coarse", opt);
  ASSERT_EQ(setenv("GDMR_PRESIZE_MIN_TRIANGLES", "0", 1), 0);
  const Outcome presized = refine(GetParam(), "lake_superior_coarse", opt);
  unsetenv("GDMR_PRESIZE_MIN_TRIANGLES");
  const std::string what = "presized arrays on " + GetParam();
  EXPECT_LT(presized.report.resident_submits, grown.report.resident_submits) << what;
  expect_same_outcome(ref.report, presized.report, what);
  expect_same_mesh(ref.mesh, presized.mesh, what);
  expect_mode(presized, true, what);
}

// The mesh's upload and fetch through the chunked staging slots (refine/gpu_host.h; meshes of 16 MiB and more
// take them, GDMR_STAGED_TRANSFER_MIN=0 sends this small one through them) give the same mesh.
TEST_P(ResidentMemory, StagedTransfersKeepTheMesh) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  const RefineOptions opt = device_mis(30, 2);
  const Outcome& ref = reference("lake_superior_coarse_q30_a2", "lake_superior_coarse", opt);
  // Slots of 4 MiB (one chunk per array here) and of 64 KiB (many chunks, every slot reused).
  for (const char* slot : {"4194304", "65536"}) {
    ASSERT_EQ(setenv("GDMR_STAGED_TRANSFER_MIN", "0", 1), 0);
    ASSERT_EQ(setenv("GDMR_STAGED_SLOT_BYTES", slot, 1), 0);
    const Outcome r = refine(GetParam(), "lake_superior_coarse", opt);
    unsetenv("GDMR_STAGED_TRANSFER_MIN");
    unsetenv("GDMR_STAGED_SLOT_BYTES");
    const std::string what = "staged transfers, slots of " + std::string(slot) + " bytes, on " + GetParam();
    expect_same_outcome(ref.report, r.report, what);
    expect_same_mesh(ref.mesh, r.mesh, what);
  }
}

// The fetch's host arrays and staging slots readied while the loop runs (refine/gpu_fetch_ahead.h; for runs whose
// final size is known and large, from the first long batch: GDMR_PRESIZE_MIN_TRIANGLES=0,
// GDMR_STAGED_TRANSFER_MIN=0 and GDMR_FETCH_AHEAD_AFTER_MS=0 take this one) give
// the same mesh as the fetch that sizes its arrays itself (GDMR_FETCH_AHEAD=0), and every fetch of a run in the
// viewer's way (a fetch after each batch: the readied arrays serve the first, the others size their own) too.
TEST_P(ResidentMemory, FetchReadiedDuringTheLoopKeepsTheMesh) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  const RefineOptions opt = device_mis(30, 2);
  const Outcome& ref = reference("lake_superior_coarse_q30_a2", "lake_superior_coarse", opt);
  ASSERT_EQ(setenv("GDMR_PRESIZE_MIN_TRIANGLES", "0", 1), 0);
  ASSERT_EQ(setenv("GDMR_STAGED_TRANSFER_MIN", "0", 1), 0);
  ASSERT_EQ(setenv("GDMR_FETCH_AHEAD_AFTER_MS", "0", 1), 0);  // from the first batch on
  for (const char* ahead : {"1", "0"}) {
    ASSERT_EQ(setenv("GDMR_FETCH_AHEAD", ahead, 1), 0);
    const Outcome r = refine(GetParam(), "lake_superior_coarse", opt);
    const std::string what = std::string("fetch ahead ") + ahead + " on " + GetParam();
    expect_same_outcome(ref.report, r.report, what);
    expect_same_mesh(ref.mesh, r.mesh, what);
  }
  ASSERT_EQ(setenv("GDMR_FETCH_AHEAD", "1", 1), 0);
  {
    Mesh mesh = input("lake_superior_coarse").init.mesh;
    BackendHandle b = make_test_backend(GetParam());
    Refiner refiner(*b, mesh, opt);
    Mesh seen;
    uint32_t fetches = 0;
    refiner.run([&](const IterationStats&) {
      b.backend->fetch(seen);
      ++fetches;
      return true;
    });
    EXPECT_GT(fetches, 1u);
    expect_same_mesh(ref.mesh, mesh, "fetch ahead, a fetch per iteration, on " + GetParam());
    expect_same_mesh(ref.mesh, seen, "the last of those fetches on " + GetParam());
  }
  unsetenv("GDMR_FETCH_AHEAD");
  unsetenv("GDMR_FETCH_AHEAD_AFTER_MS");
  unsetenv("GDMR_STAGED_TRANSFER_MIN");
  unsetenv("GDMR_PRESIZE_MIN_TRIANGLES");
}

INSTANTIATE_TEST_SUITE_P(Gpu, ResidentMemory, ::testing::ValuesIn(gpu_backends()), backend_param_name);
// A build without any GPU backend has nothing to run here.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ResidentMemory);

}  // namespace
}  // namespace gdmr
