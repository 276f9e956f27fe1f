// The GPU-resident loop (RefineOptions::resident with --mis device; refine/driver.cpp Refiner::iterate_resident,
// layout.h "The GPU-resident loop"): whole iterations recorded on the device, resident_batch of them per submit.
// The serial reference has no resident loop, so on it the driver runs the same rule pass by pass (ClaimMis): that
// refinement, computed once per case, is what every GPU backend must reproduce bit for bit, for every batch size
// and with the host driving the passes (--loop passes) — the mesh arrays, the iteration count and each iteration's
// candidates, winners and triangles, the stop and its message. Then the stops the device itself decides (Steiner
// cap, mean quality) and the one the host decides (iteration cap), the observer seeing every iteration of a batch,
// the halt when an iteration's recorded flip rounds run out (GDMR_HALT_FLIPS). The loop's memory (growth, presized
// arrays, the transfers) is tests/test_resident_memory.cpp; the CLI switches are tests/test_resident_cli.cpp.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

#include "resident_fixture.h"

namespace gdmr {
namespace {

using namespace resident_test;

// ---- 1. The same refinement as the reference, for every batch size and with the host driving the passes -------

class ResidentLoop : public ::testing::TestWithParam<std::tuple<std::string, size_t>> {};

TEST_P(ResidentLoop, SameMeshAndIterationsAsTheReferenceForEveryBatchAndThePasses) {
  const std::string backend = std::get<0>(GetParam());
  GDMR_SKIP_IF_UNAVAILABLE(backend);
  const Case& c = kCases[std::get<1>(GetParam())];
  const Outcome& ref = reference(c.name, c.asset, c.opt);
  ASSERT_GT(ref.report.iterations, 5u);
  Outcome resident8;
  for (const uint32_t batch : {1u, 3u, 8u}) {
    RefineOptions o = c.opt;
    o.resident_batch = batch;
    const std::string what = std::string(c.name) + " on " + backend + ", " + label(o, batch);
    Outcome r = refine(backend, c.asset, o);
    expect_same_outcome(ref.report, r.report, what);
    expect_same_mesh(ref.mesh, r.mesh, what);
    expect_mode(r, true, what);
    if (batch == 8) resident8 = std::move(r);
  }
  RefineOptions o = c.opt;
  o.resident = false;
  const std::string what = std::string(c.name) + " on " + backend + ", passes";
  const Outcome passes = refine(backend, c.asset, o);
  expect_same_outcome(ref.report, passes.report, what);
  expect_same_mesh(ref.mesh, passes.mesh, what);
  expect_mode(passes, false, what);
  // On one backend the resident loop flips in the same rounds as the host-driven passes: the same flip counts.
  EXPECT_EQ(first_iteration_difference(passes.report, resident8.report, true), "") << c.name << " on " << backend
                                                                                     << ": resident vs passes";
}

class ResidentRuns : public ::testing::TestWithParam<std::string> {};

// The guitar at -q30 -Y really does run out of recorded flip rounds: driven batch by batch through the backend
// interface, some iteration used all kResidentFlipRounds (the device halted it, the host finished its flips), and
// every such iteration that was not its batch's last cost the batch one more submit. The mesh is still the
// reference's (the case above checks the whole refinement).
TEST_P(ResidentRuns, FlipRoundsRunOutAndTheHostFinishesThem) {
  const std::string backend = GetParam();
  GDMR_SKIP_IF_UNAVAILABLE(backend);
  const Case& c = kCases[2];
  ASSERT_EQ(std::string(c.asset), "guitar");
  const Outcome& ref = reference(c.name, c.asset, c.opt);
  BackendHandle b = make_test_backend(backend);
  Mesh mesh = input(c.asset).init.mesh;
  b->load(mesh, c.opt);
  b->census();
  std::vector<DeviceIteration> all;
  uint32_t halted_mid_batch = 0, extra_submits = 0, batches = 0;
  for (ResidentBatch batch; batch.halt == ResidentBatch::Halt::kNone && batches < 100; ++batches) {
    batch = ResidentBatch{};
    ASSERT_TRUE(b->run_resident(8, UINT64_MAX, -1, batch));
    ASSERT_GE(batch.submits, 1u);
    for (size_t k = 0; k < batch.iterations.size(); ++k)
      if (batch.iterations[k].flip_rounds >= kResidentFlipRounds && k + 1 < batch.iterations.size()) ++halted_mid_batch;
    extra_submits += batch.submits - 1;
    all.insert(all.end(), batch.iterations.begin(), batch.iterations.end());
  }
  uint32_t out_of_rounds = 0;
  for (const DeviceIteration& d : all) {
    EXPECT_LE(d.flip_rounds, kResidentFlipRounds);
    out_of_rounds += d.flip_rounds == kResidentFlipRounds;
  }
  EXPECT_GT(out_of_rounds, 0u) << "no iteration of " << c.name << " needed more than " << kResidentFlipRounds
                               << " flip rounds: the case no longer exercises GDMR_HALT_FLIPS";
  EXPECT_GE(extra_submits, halted_mid_batch);
  ASSERT_EQ(all.size(), ref.report.iterations);
  for (size_t k = 0; k < all.size(); ++k) {
    EXPECT_EQ(all[k].candidates, ref.report.per_iteration[k].candidates) << "iteration " << k;
    EXPECT_EQ(all[k].winners, ref.report.per_iteration[k].winners) << "iteration " << k;
    EXPECT_EQ(all[k].triangles, ref.report.per_iteration[k].triangles) << "iteration " << k;
  }
  Mesh got = mesh;
  b->fetch(got);
  expect_same_mesh(ref.mesh, got, std::string(c.name) + " through run_resident");
}


// The CUDA backend runs a batch that can reach only a few thousand triangles as one launch of one block
// (resident_block_kernel, cuda_passes.cu), larger ones as a launch per pass. Forced one way or the other
// (GDMR_CUDA_BLOCK_LOOP_TRIANGLES: 0 never, 2^30 always), every case gives the reference's mesh and iterations,
// at batch 1 (a launch per iteration) and 8.
TEST_P(ResidentRuns, CudaOneLaunchLoopAndLaunchPerPassGiveTheSameMesh) {
  if (GetParam() != "cuda") GTEST_SKIP() << "only the CUDA backend has the one-launch loop";
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  for (const Case& c : kCases) {
    const Outcome& ref = reference(c.name, c.asset, c.opt);
    for (const char* max_triangles : {"0", "1073741824"})
      for (const uint32_t batch : {1u, 8u}) {
        RefineOptions o = c.opt;
        o.resident_batch = batch;
        ASSERT_EQ(setenv("GDMR_CUDA_BLOCK_LOOP_TRIANGLES", max_triangles, 1), 0);
        const Outcome r = refine(GetParam(), c.asset, o);
        unsetenv("GDMR_CUDA_BLOCK_LOOP_TRIANGLES");
        const std::string what = std::string(c.name) + ", one launch up to " + max_triangles + " triangles, batch " +
                                 std::to_string(batch);
        expect_same_outcome(ref.report, r.report, what);
        expect_same_mesh(ref.mesh, r.mesh, what);
        expect_mode(r, true, what);
      }
  }
}

// ---- 2. Stops --------------------------------------------------------------------------------------------------

// -S500: the device cuts the set that would pass the cap and halts after that iteration's flips.
TEST_P(ResidentRuns, SteinerCap) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  RefineOptions opt = device_mis(30, 0.5);
  opt.max_steiner = 500;
  const Outcome& ref = reference("lake_superior_coarse_q30_a0.5_S500", "lake_superior_coarse", opt);
  ASSERT_EQ(ref.report.stop, StopReason::kSteinerCap);
  ASSERT_EQ(ref.report.steiner_points, 500u);
  for (const uint32_t batch : {1u, 3u, 8u}) {
    opt.resident_batch = batch;
    const std::string what = "-S500 on " + GetParam() + ", batch " + std::to_string(batch);
    const Outcome r = refine(GetParam(), "lake_superior_coarse", opt);
    EXPECT_EQ(r.report.stop, StopReason::kSteinerCap) << what;
    EXPECT_EQ(r.report.steiner_points, 500u) << what;
    EXPECT_EQ(r.mesh.num_steiner(), 500u) << what;
    expect_same_outcome(ref.report, r.report, what);
    expect_same_mesh(ref.mesh, r.mesh, what);
    expect_mode(r, true, what);
  }
}

// --mean-quality 0.8 at -q25: the device tests the mean after each triangle classify, like the host.
TEST_P(ResidentRuns, MeanQuality) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  RefineOptions opt = device_mis(25);
  opt.mean_quality_stop = 0.8;
  const Outcome& ref = reference("lake_superior_coarse_q25_mean0.8", "lake_superior_coarse", opt);
  ASSERT_EQ(ref.report.stop, StopReason::kMeanQuality);
  for (const uint32_t batch : {3u, 8u}) {
    opt.resident_batch = batch;
    const std::string what = "--mean-quality 0.8 on " + GetParam() + ", batch " + std::to_string(batch);
    const Outcome r = refine(GetParam(), "lake_superior_coarse", opt);
    EXPECT_EQ(r.report.stop, StopReason::kMeanQuality) << what;
    EXPECT_EQ(r.report.iterations, ref.report.iterations) << what;
    expect_same_outcome(ref.report, r.report, what);
    expect_same_mesh(ref.mesh, r.mesh, what);
    expect_mode(r, true, what);
  }
}

// --max-iterations 5: the host shortens the batch (8 -> 5; 3 -> 3 + 2), and stops after exactly 5.
TEST_P(ResidentRuns, IterationCap) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  RefineOptions opt = device_mis(30, 0.5);
  opt.max_iterations = 5;
  const Outcome& ref = reference("lake_superior_coarse_q30_a0.5_it5", "lake_superior_coarse", opt);
  ASSERT_EQ(ref.report.stop, StopReason::kIterationCap);
  ASSERT_EQ(ref.report.iterations, 5u);
  for (const uint32_t batch : {1u, 3u, 8u}) {
    opt.resident_batch = batch;
    const std::string what = "--max-iterations 5 on " + GetParam() + ", batch " + std::to_string(batch);
    const Outcome r = refine(GetParam(), "lake_superior_coarse", opt);
    EXPECT_EQ(r.report.stop, StopReason::kIterationCap) << what;
    EXPECT_EQ(r.report.iterations, 5u) << what;
    EXPECT_EQ(r.report.per_iteration.size(), 5u) << what;
    expect_same_outcome(ref.report, r.report, what);
    expect_same_mesh(ref.mesh, r.mesh, what);
    expect_mode(r, true, what);
  }
}

// Convergence: the device halts at the classify that finds nothing to do, and the driver words the stop from that
// classify's census exactly as the reference does (every wording: none left, none left but the exempt, some left
// that no insertion can fix).
TEST_P(ResidentRuns, ConvergenceMessageIsTheReferences) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  std::vector<std::string> messages;
  for (const Case& c : kCases) {
    const Outcome& ref = reference(c.name, c.asset, c.opt);
    ASSERT_EQ(ref.report.stop, StopReason::kConverged) << c.name;
    const Outcome r = refine(GetParam(), c.asset, c.opt);
    EXPECT_EQ(r.report.stop, StopReason::kConverged) << c.name;
    EXPECT_EQ(r.report.stop_message, ref.report.stop_message) << c.name;
    EXPECT_EQ(meets_bounds(r.report), meets_bounds(ref.report)) << c.name;
    messages.push_back(ref.report.stop_message);
  }
  // The cases cover the three wordings (so a wrong census in the halt record would show).
  EXPECT_NE(std::find(messages.begin(), messages.end(), "no poor triangle left"), messages.end());
  EXPECT_NE(std::find(messages.begin(), messages.end(), "no poor triangle left except next to small input angles"),
            messages.end());
  EXPECT_NE(std::find_if(messages.begin(), messages.end(),
                         [](const std::string& m) { return m.find("that no insertion can fix") != std::string::npos; }),
            messages.end());
}

// ---- 3. The observer sees every iteration of a batch ---------------------------------------------------------------

TEST_P(ResidentRuns, ObserverSeesEveryResidentIteration) {
  GDMR_SKIP_IF_UNAVAILABLE(GetParam());
  const Case& c = kCases[1];
  for (const uint32_t batch : {3u, 8u}) {
    RefineOptions opt = c.opt;
    opt.resident_batch = batch;
    Mesh mesh = input(c.asset).init.mesh;
    BackendHandle b = make_test_backend(GetParam());
    Refiner refiner(*b, mesh, opt);
    std::vector<IterationStats> seen;
    const RefineReport& rep = refiner.run([&](const IterationStats& it) {
      seen.push_back(it);
      return true;
    });
    EXPECT_EQ(seen.size(), rep.iterations) << "batch " << batch;
    ASSERT_EQ(seen.size(), rep.per_iteration.size()) << "batch " << batch;
    for (size_t k = 0; k < seen.size(); ++k) {
      EXPECT_EQ(seen[k].iteration, k) << "batch " << batch;
      EXPECT_TRUE(seen[k].resident) << "batch " << batch << ", iteration " << k;
      EXPECT_EQ(seen[k].triangles, rep.per_iteration[k].triangles) << "batch " << batch << ", iteration " << k;
    }
    EXPECT_GT(rep.seconds_resident, 0) << "batch " << batch;
  }
  // An observer that says stop in the middle of a batch is asked no more, and the run ends as aborted.
  RefineOptions opt = c.opt;
  opt.resident_batch = 8;
  Mesh mesh = input(c.asset).init.mesh;
  BackendHandle b = make_test_backend(GetParam());
  Refiner refiner(*b, mesh, opt);
  uint32_t calls = 0;
  const RefineReport& rep = refiner.run([&](const IterationStats&) { return ++calls < 3; });
  EXPECT_EQ(calls, 3u);
  EXPECT_EQ(rep.stop, StopReason::kAborted);
  const CheckReport cr = check_mesh(mesh, CheckOptions{});
  EXPECT_TRUE(cr.ok) << cr.summary();
}

INSTANTIATE_TEST_SUITE_P(Gpu, ResidentLoop,
                         ::testing::Combine(::testing::ValuesIn(gpu_backends()),
                                            ::testing::Range<size_t>(0, std::size(kCases))),
                         [](const ::testing::TestParamInfo<std::tuple<std::string, size_t>>& info) {
                           return std::get<0>(info.param) + "_" + kCases[std::get<1>(info.param)].name;
                         });
INSTANTIATE_TEST_SUITE_P(Gpu, ResidentRuns, ::testing::ValuesIn(gpu_backends()), backend_param_name);
// A build without any GPU backend has nothing to run here.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ResidentLoop);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ResidentRuns);

}  // namespace
}  // namespace gdmr
