// The GPU-resident loop (RefineOptions::resident with --mis device; refine/driver.cpp Refiner::iterate_resident,
// layout.h "The GPU-resident loop"): whole iterations recorded on the device, resident_batch of them per submit.
// The serial reference has no resident loop, so on it the driver runs the same rule pass by pass (ClaimMis): that
// refinement, computed once per case, is what every GPU backend must reproduce bit for bit, for every batch size
// and with the host driving the passes (--loop passes) — the mesh arrays, the iteration count and each iteration's
// candidates, winners and triangles, the stop and its message. Then the stops the device itself decides (Steiner
// cap, mean quality) and the one the host decides (iteration cap), buffers that must grow inside a batch, the
// observer seeing every iteration of a batch, the halt when an iteration's recorded flip rounds run out
// (GDMR_HALT_FLIPS). The CLI switches are tests/test_resident_cli.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "refine/gpu_host.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

// The GPU backends of this build (their tests skip on a machine without the device).
std::vector<std::string> gpu_backends() {
  std::vector<std::string> b;
  for (const std::string& name : test_backends())
    if (name != "cpu") b.push_back(name);
  return b;
}

Pslg load(const std::string& name) {
  Pslg p = read_pslg(std::string(GDMR_ASSETS_DIR) + "/" + name + ".poly");
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  return p;
}

// The input and initial triangulation of an asset, built once per test binary.
struct Input {
  Pslg pslg;
  InitialTriangulation init;
};
const Input& input(const std::string& asset) {
  static std::map<std::string, Input> cache;
  auto it = cache.find(asset);
  if (it == cache.end()) {
    Input in;
    in.pslg = load(asset);
    in.init = triangulate(in.pslg, {});
    it = cache.emplace(asset, std::move(in)).first;
  }
  return it->second;
}

// -q<deg> [-a<area>] with the device MIS and the resident loop (the defaults of both resident switches).
RefineOptions device_mis(double min_angle_deg, double max_area = -1) {
  RefineOptions o;
  o.quality = true;
  o.min_angle_deg = min_angle_deg;
  o.max_area = max_area;
  o.device_mis = true;
  o.resident = true;
  return o;
}

struct Outcome {
  Mesh mesh;
  RefineReport report;
  uint32_t steps = 0;  // Refiner::step() calls (each runs at most one resident batch)
};

// Refines the asset's initial mesh on `backend`, one step() at a time (counting them), then run() to deliver.
Outcome refine(const std::string& backend, const std::string& asset, const RefineOptions& opt) {
  Outcome r;
  r.mesh = input(asset).init.mesh;
  BackendHandle b = make_test_backend(backend);
  if (!b) throw std::runtime_error("backend " + backend + " has no usable device here");
  Refiner refiner(*b, r.mesh, opt);
  do ++r.steps;
  while (refiner.step());
  r.report = refiner.run();
  return r;
}

// The serial reference of a case (device MIS pass by pass on the cpu backend), computed once per test binary.
const Outcome& reference(const std::string& key, const std::string& asset, const RefineOptions& opt) {
  static std::map<std::string, Outcome> cache;
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, refine("cpu", asset, opt)).first;
  return it->second;
}

// "" when equal, else the first differing element (bitwise for the coordinates: -0 and 0 differ, as they would
// in the files).
template <class T>
std::string first_difference(const char* what, const MeshArray<T>& ref, const MeshArray<T>& got) {
  std::ostringstream s;
  if (ref.size() != got.size()) {
    s << what << ": " << got.size() << " elements, the reference has " << ref.size() << "; ";
  }
  const size_t n = std::min(ref.size(), got.size());
  for (size_t i = 0; i < n; ++i) {
    if (std::memcmp(&ref[i], &got[i], sizeof(T)) == 0) continue;
    s << what << "[" << i << "] differs";
    if constexpr (std::is_same_v<T, Vec2>)
      s.precision(17), s << ": (" << got[i].x << ", " << got[i].y << ") vs the reference's (" << ref[i].x << ", "
                         << ref[i].y << ")";
    else
      s << ": " << got[i] << " vs the reference's " << ref[i];
    return s.str();
  }
  return s.str();
}

// Every array of the refined mesh, bit for bit.
void expect_same_mesh(const Mesh& ref, const Mesh& got, const std::string& what) {
  for (const std::string& d :
       {first_difference("points", ref.points, got.points), first_difference("vert_kind", ref.vert_kind, got.vert_kind),
        first_difference("tri_v", ref.tri_v, got.tri_v), first_difference("tri_n", ref.tri_n, got.tri_n),
        first_difference("tri_seg", ref.tri_seg, got.tri_seg),
        first_difference("tri_region", ref.tri_region, got.tri_region)})
    EXPECT_EQ(d, "") << what;
}

std::string describe(const IterationStats& it) {
  std::ostringstream s;
  s << (it.segment_phase ? "segment phase" : "triangle phase") << ", " << it.candidates << " candidates, "
    << it.winners << " winners, " << it.triangles << " triangles, " << it.poor << " poor, " << it.flips << " flips";
  return s.str();
}

// "" when both runs took the same iterations (phase, candidates, winners, triangles, poor; flips too when asked:
// the serial reference flips edge by edge, so only the GPU runs of one backend count their flips alike), else the
// first that differs.
std::string first_iteration_difference(const RefineReport& ref, const RefineReport& got, bool flips = false) {
  const size_t n = std::min(ref.per_iteration.size(), got.per_iteration.size());
  for (size_t k = 0; k < n; ++k) {
    const IterationStats &a = ref.per_iteration[k], &b = got.per_iteration[k];
    const bool same = a.segment_phase == b.segment_phase && a.candidates == b.candidates && a.winners == b.winners &&
                      a.triangles == b.triangles && a.poor == b.poor && (!flips || a.flips == b.flips) &&
                      std::abs(a.worst_ratio - b.worst_ratio) <= 1e-6 * a.worst_ratio;
    if (!same)
      return "iteration " + std::to_string(k) + ": " + describe(b) + "; the reference: " + describe(a);
  }
  if (ref.per_iteration.size() != got.per_iteration.size())
    return std::to_string(got.per_iteration.size()) + " iterations recorded, the reference " +
           std::to_string(ref.per_iteration.size());
  return "";
}

// The report's outcome: stop, message, counts, final census.
void expect_same_outcome(const RefineReport& ref, const RefineReport& got, const std::string& what) {
  EXPECT_EQ(got.stop, ref.stop) << what << ": " << to_string(got.stop) << " vs " << to_string(ref.stop);
  EXPECT_EQ(got.stop_message, ref.stop_message) << what;
  EXPECT_EQ(got.iterations, ref.iterations) << what;
  EXPECT_EQ(got.steiner_points, ref.steiner_points) << what;
  EXPECT_EQ(got.exempt_triangles, ref.exempt_triangles) << what;
  EXPECT_EQ(got.final.triangles, ref.final.triangles) << what;
  EXPECT_EQ(got.final.poor, ref.final.poor) << what;
  EXPECT_EQ(got.final.exempt, ref.final.exempt) << what;
  EXPECT_NEAR(got.final.mean_quality, ref.final.mean_quality, 1e-6) << what;  // GPU: a 2^-24 fixed-point sum
  EXPECT_EQ(first_iteration_difference(ref, got), "") << what;
}

// Every iteration ran where the mode says, and the resident loop took at least one submit per batch.
void expect_mode(const Outcome& r, bool resident, const std::string& what) {
  for (const IterationStats& it : r.report.per_iteration)
    ASSERT_EQ(it.resident, resident) << what << ": iteration " << it.iteration;
  if (resident) {
    // Every step but the last ran a batch; the last ran one unless the iteration cap ended it first.
    EXPECT_GE(r.report.resident_submits, r.steps - 1) << what;
  } else {
    EXPECT_EQ(r.report.resident_submits, 0u) << what;
  }
}

std::string label(const RefineOptions& o, uint32_t batch) {
  return (o.resident ? "resident, batch " + std::to_string(batch) : std::string("passes"));
}

// ---- 1. The same refinement as the reference, for every batch size and with the host driving the passes -------

struct Case {
  const char* name;
  const char* asset;
  RefineOptions opt;
};

Case with_y(Case c) {
  c.opt.no_boundary_steiner = 1;
  return c;
}

// Sizes for lavapipe (compute shaders on the CPU): -a0.5 would give Lake Superior 251 000 triangles (about 50 s
// here for the four GPU runs); -a20 gives 6 900 in 28 iterations. The caps below still use -a0.5 (they stop early).
const Case kCases[] = {
    {"lake_superior_coarse_q30_a20", "lake_superior_coarse", device_mis(30, 20)},
    {"square_holes_q30_a0002", "square_holes", device_mis(30, 0.0002)},  // 6 900 triangles, 22 iterations
    // -Y: the splits the boundary would need are forbidden, so poor triangles next to it stay (18 of them) and
    // iterations flip long chains; some need more than the 10 flip rounds an iteration records (GDMR_HALT_FLIPS).
    with_y({"guitar_q30_Y", "guitar", device_mis(30)}),
    // Small input angles: the exemption, concentric shells, and a convergence message about both.
    {"small_angles_q30", "small_angles", device_mis(30)},
};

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

// ---- 3. Growth inside a batch ------------------------------------------------------------------------------------

// 322 triangles to over 60 000 at batch 8: the buffers start at twice the initial mesh and a batch reserves 1.5x
// the mesh it starts from, so the device halts for room (GDMR_HALT_GROW) and the host re-runs the iteration.
TEST_P(ResidentRuns, BuffersGrowInsideABatch) {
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
TEST_P(ResidentRuns, PresizedArraysNeedFewerGrowthHalts) {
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
TEST_P(ResidentRuns, StagedTransfersKeepTheMesh) {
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
TEST_P(ResidentRuns, FetchReadiedDuringTheLoopKeepsTheMesh) {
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

// ---- 4. The observer sees every iteration of a batch ---------------------------------------------------------------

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
