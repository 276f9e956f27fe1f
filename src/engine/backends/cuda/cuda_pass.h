// What the host hands every CUDA kernel, and the launcher the host calls. Plain C++ (no device code), included by
// the host class (cuda_backend.cpp, compiled by the host compiler) and by the kernels (cuda_passes.cu), so both
// sides agree on these records byte for byte.
//
// The Vulkan passes read their buffers through a table of device addresses in a buffer and their scalars from
// push constants; here the same table (GDMR_BUF_* order, core/layout.h) and the same scalars travel as one kernel
// argument (224 bytes, well inside CUDA's 4 KiB parameter space), so a buffer that grew or a work list that was
// swapped needs no table upload: the next launch simply carries the new pointers.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>

#include <cuda_runtime_api.h>

#include "../../core/layout.h"

namespace gdmr::cuda {

// The scalars of a pass: the Vulkan push-constant block (PassParams in shaders/mesh.glsl) without the table address.
struct PassParams {
  double ratio_bound2 = std::numeric_limits<double>::infinity();  // squared radius-edge bound (1 / (4 sin^2 theta)); +inf when no angle bound
  double off_constant = 0;          // steiner_point's off (core/rules_math.h, refine/rule_params.h), 0: circumcentres
  double lens = 0;                  // encroaches' lens, 0: diametral circles
  double max_area = -1;             // global area bound, <= 0: none
  uint32_t n = 0;                   // items in this launch
  uint32_t epoch = 0;               // increases with every pass that stamps buffers
  uint32_t num_triangles = 0, num_vertices = 0, num_segments = 0;
  uint32_t flags = 0;               // GDMR_PF_* (core/layout.h)
  uint32_t cand_capacity = 0, fp_capacity = 0, work_capacity = 0;
  uint32_t base = 0;                // unused, kept so the block reads like the GLSL one
};

struct PassArgs {
  void* buf[GDMR_NUM_BUFFERS] = {};  // device pointers, indexed by GDMR_BUF_*
  PassParams p;
};

// The 56-byte candidate record: GpuCandidate in shaders/mesh.glsl, struct Candidate in refine/candidates.h
// (cuda_backend.cpp checks every offset against Candidate, so candidates download straight into a CandidateSet).
struct DeviceCandidate {
  double px, py;
  double priority;
  uint32_t kind, loc, where, source, segment, fp_begin, fp_count, new_triangles;
};
static_assert(sizeof(DeviceCandidate) == 56, "DeviceCandidate must match GpuCandidate (56 bytes)");

// One kernel per GLSL compute shader, same names.
enum class Kernel : int {
  kCensus,
  kClassifySegments,
  kClassifyTriangles,
  kInsert,
  kInsertLink,
  kFlipMark,
  kFlipApply,
  kFlipLink,
  kMisClaim,
  kMisCheck,
  kLoopPlan,    // the resident loop (cuda_loop.cuh): one thread, pc.n = the GDMR_PLAN_* step
  kScanReduce,  // 256 threads per block, one block per scan tile
  kScanTiles,   // one block
  kScanEmit,
  kCount
};
const char* kernel_name(Kernel k);

// Launches kernel `k` over args.p.n items (nothing when n == 0) on the legacy default stream, so launches and
// cudaMemcpy calls run in issue order. Returns the launch's error (cudaGetLastError), not the kernel's outcome.
cudaError_t launch(Kernel k, const PassArgs& args);
// Launches kernel `k` with `blocks` blocks of its size whatever args.p.n says: the resident loop, where the count
// lives on the device (GDMR_PF_RESIDENT) and the kernels' grid-stride loops cover it with a bounded grid.
cudaError_t launch_grid(Kernel k, const PassArgs& args, unsigned blocks);

// The resident loop of a small mesh in one launch (resident_block_kernel, cuda_passes.cu): every pass of every
// iteration runs in one launch of one block, with a barrier between passes, instead of 57 launches an iteration
// (each a few microseconds of launch and drain, which is all a pass over a few thousand triangles costs). The
// steps are the host's plan of one iteration (refine/gpu_resident_host.h resident_iteration_steps), each with
// what resident_launches gives its parameters: the kernel, the plan step or dispatch slot, the crossed work lists
// of odd flip rounds, and the epoch as an offset from the iteration's first.
struct BlockLoopStep {
  uint8_t kernel;  // Kernel
  uint8_t arg;     // GDMR_PLAN_* for kLoopPlan, else the dispatch slot
  uint8_t swap;    // GDMR_PF_SWAP_WORK for this pass
  uint8_t epoch;   // epoch - (the epoch before the iteration's first step)
};
inline constexpr uint32_t kBlockLoopMaxSteps = 64;
struct BlockLoopArgs {
  PassArgs a;                 // the buffers and the parameters every step shares (flags without SWAP_WORK)
  uint32_t iterations = 0;    // iterations queued (the loop stops early at a halt, as the launches would idle)
  uint32_t epoch_base = 0;    // the epoch before iteration 0's first step
  uint32_t epochs = 0;        // epochs per iteration
  uint32_t steps = 0;         // entries of step[]
  BlockLoopStep step[kBlockLoopMaxSteps] = {};
};
// Threads of that block: the scan passes' block size, which their shared-memory scans assume. (A cooperative grid
// of several blocks, a grid barrier between passes, and a block of 1024 threads, 64 registers each instead of
// 186, both took the paper's domains 1.3-2x as long: H100 runs 18 and 19, docs/BENCHMARKS.md.)
inline constexpr unsigned kBlockLoopThreads = 256;
cudaError_t launch_resident_block(const BlockLoopArgs& args);

// Asks the runtime for every kernel's attributes: fails (cudaErrorNoKernelImageForDevice, typically) when this
// build holds no code the current device can run, before any pass is attempted.
cudaError_t probe_kernels();

}  // namespace gdmr::cuda
