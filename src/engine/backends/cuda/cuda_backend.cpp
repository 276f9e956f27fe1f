// The host half of the CUDA backend: the API calls under the flow both GPU hosts share
// (refine/gpu_backend_flow.h): buffers, copies, kernel launches on the legacy stream, and the resident loop's
// batches queued launch by launch.
#include "backends/cuda/cuda_backend.h"

#include <cuda_runtime_api.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "backends/cuda/cuda_buffer.h"
#include "backends/cuda/cuda_check.h"
#include "backends/cuda/cuda_pass.h"
#include "backends/cuda/cuda_profiler.h"
#include "backends/cuda/cuda_staging.h"
#include "core/error.h"
#include "refine/gpu_backend_flow.h"

namespace gdmr {
namespace {

using cuda::DeviceCandidate;
using cuda::Kernel;
using cuda::PassArgs;
using cuda::PassParams;

// The device record is the host record, offset for offset, so candidates need no conversion.
static_assert(sizeof(Candidate) == sizeof(DeviceCandidate));
static_assert(offsetof(Candidate, point) == offsetof(DeviceCandidate, px));
static_assert(offsetof(Candidate, priority) == offsetof(DeviceCandidate, priority));
static_assert(offsetof(Candidate, kind) == offsetof(DeviceCandidate, kind));
static_assert(offsetof(Candidate, loc) == offsetof(DeviceCandidate, loc));
static_assert(offsetof(Candidate, where) == offsetof(DeviceCandidate, where));
static_assert(offsetof(Candidate, source) == offsetof(DeviceCandidate, source));
static_assert(offsetof(Candidate, segment) == offsetof(DeviceCandidate, segment));
static_assert(offsetof(Candidate, fp_begin) == offsetof(DeviceCandidate, fp_begin));
static_assert(offsetof(Candidate, fp_count) == offsetof(DeviceCandidate, fp_count));
static_assert(offsetof(Candidate, new_triangles) == offsetof(DeviceCandidate, new_triangles));
static_assert(sizeof(Vec2) == 16 && sizeof(Segment) == 12, "mesh arrays must be the device layout");

[[noreturn]] void no_gpu(cudaError_t err) {
  throw std::runtime_error(std::string("CUDA backend needs an NVIDIA GPU: ") + cudaGetErrorString(err));
}

// The device to use, or a clear error when there is none.
int pick_device(int requested) {
  int count = 0;
  const cudaError_t err = cudaGetDeviceCount(&count);
  if (err != cudaSuccess) no_gpu(err);
  if (count == 0) no_gpu(cudaErrorNoDevice);
  int device = requested;
  if (device < 0) {
    const char* env = std::getenv("GDMR_CUDA_DEVICE");
    device = env && *env ? std::atoi(env) : 0;
  }
  if (device < 0 || device >= count)
    throw std::runtime_error("CUDA device " + std::to_string(device) + " requested, but " + std::to_string(count) +
                             " device(s) present");
  return device;
}

class CudaBackend final : public GpuBackendFlow<CudaBackend, CudaBackendApi, PassParams> {
 public:
  // mis_claim and win_at come zero-filled (CudaBuffer): the resident loop finds them clean.
  static constexpr bool kClaimsStartDirty = false;

  explicit CudaBackend(const CudaBackendOptions& opt) {
    device_ = pick_device(opt.device);
    cudaError_t err = cudaSetDevice(device_);
    if (err == cudaSuccess) err = cudaGetDeviceProperties(&prop_, device_);
    if (err != cudaSuccess) no_gpu(err);
    // Fails here, not at the first pass, when the build has no code for this device (CMAKE_CUDA_ARCHITECTURES).
    err = cuda::probe_kernels();
    if (err != cudaSuccess) {
      (void)cudaGetLastError();
      throw std::runtime_error(std::string("CUDA backend needs an NVIDIA GPU: ") + cudaGetErrorString(err) + " (" +
                               prop_.name + ", compute capability " + std::to_string(prop_.major) + "." +
                               std::to_string(prop_.minor) + ")");
    }
    if (opt.profile) profiler_ = std::make_unique<CudaProfiler>();
  }

  std::string name() const override { return "cuda (" + device_name() + ")"; }
  std::string device_name() const override { return prop_.name; }
  std::vector<CudaPassProfile> profile() const override { return profile_.longest_first(); }
  uint64_t device_bytes() const override {
    uint64_t total = 0;
    for (const auto& b : buf_) total += b.size();
    return total;
  }
  uint64_t peak_device_bytes() const override { return std::max(peak_bytes_, device_bytes()); }

  // ---- The API calls of refine/gpu_backend_flow.h ----
  const char* api_name() const { return "cuda"; }

  // Runs one Backend pass, placing any CUDA error in it (CudaError::during): the pass, and the kernels it launched.
  template <class F>
  auto step(const char* name, F&& body) -> decltype(body()) {
    kernels_in_step_.clear();
    try {
      return body();
    } catch (const CudaError& e) {
      throw e.during(name, kernels_in_step_);
    }
  }

  void create_buffers(const Mesh& mesh, const RefineOptions& opt) {
    for (uint32_t b = 0; b < GDMR_NUM_BUFFERS; ++b) {
      const size_t bytes = kGpuBuffers[b].bytes * gpu_initial_count(b, mesh, opt);
      // The previous mesh's block serves again when it is at most twice the size and 64 KiB larger (zeroed:
      // stamps start at epoch 0): a run of a small domain otherwise spent more in 25 cudaFree / cudaMalloc pairs
      // than in its refinement. (A larger block would spare a growing run the halts it is tested for.)
      if (buf_[b].data() && buf_[b].size() >= bytes && buf_[b].size() <= 2 * bytes + (size_t(64) << 10)) {
        buf_[b].fill_zero();
        continue;
      }
      buf_[b] = CudaBuffer();  // free the previous mesh's buffer before allocating this one's
      buf_[b] = CudaBuffer(bytes, kGpuBuffers[b].name);  // zero-filled: stamps start at epoch 0
    }
    peak_bytes_ = device_bytes();
  }
  // The pinned slots, prepared for transfers of `total` bytes.
  CudaStaging& staging(uint64_t total) {
    staging_.prepare(total);
    staging_.bind(buf_);
    return staging_;
  }
  void upload_bytes(uint32_t b, const void* src, uint64_t bytes) { buf_[b].upload_bytes(src, bytes); }
  void download_bytes(uint32_t b, void* dst, uint64_t bytes) { buf_[b].download_bytes(dst, bytes); }
  uint64_t buffer_bytes(uint32_t b) const { return buf_[b].size(); }
  uint64_t max_dispatch_items() const { return UINT64_MAX; }  // grid-stride kernels: any count

  // Grows buffer b to at least `bytes` (exactly, or by 1.5x: refine/gpu_transfer.h gpu_reserve). Scratch buffers
  // (gpu_buffer_preserved) come fresh and zero-filled, the old one freed first; a mesh array is copied on its own,
  // only its old block held beside the new one (counted in the peak).
  void ensure(uint32_t b, uint64_t bytes, bool exact = false) {
    if (buf_[b].size() >= bytes) return;
    const auto t0 = std::chrono::steady_clock::now();
    const bool keep = gpu_buffer_preserved(b, work_count_);
    const size_t old = buf_[b].size();
    buf_[b].grow(exact ? bytes : std::max<size_t>(bytes, old + old / 2), keep);
    peak_bytes_ = std::max(peak_bytes_, device_bytes() + (keep ? old : 0));
    host_time("host: buffer growth", t0);
  }
  // A scratch pool holding more than twice `bytes` is replaced by a zero-filled block of `bytes`.
  void shrink_scratch(uint32_t b, uint64_t bytes) {
    if (buf_[b].size() <= 2 * bytes) return;
    buf_[b] = CudaBuffer();
    buf_[b] = CudaBuffer(bytes, kGpuBuffers[b].name);
  }
  // The next launch carries the new pointers, so nothing else needs updating.
  void swap_work_lists() { std::swap(buf_[GDMR_BUF_WORK_IN], buf_[GDMR_BUF_WORK_OUT]); }

  // The passes are launched back to back on the legacy stream; read_counters_impl() waits for them.
  void submit(const GpuSubmit& s) {
    PassArgs a = args(s.n);
    a.p.epoch = s.epoch;
    a.p.work_capacity = s.work_capacity;
    if (s.clear_mis_claims) GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_MIS_CLAIM].data(), 0, size_t(8) * nt_));
    GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_COUNTERS].data(), 0, 4 * GDMR_NUM_COUNTERS));
    for (const char* pass : s.passes)
      if (pass && s.n > 0) launch_counted(kernel_of(pass), a, 0, true);
  }
  // Waits for the pass (cudaMemcpy on the legacy stream follows every launch before it); a kernel that faulted
  // reports here.
  GpuCounters read_counters_impl() {
    GpuCounters c;
    buf_[GDMR_BUF_COUNTERS].download_bytes(c.v, sizeof c.v);
    if (profiler_) profiler_->collect(profile_);
    return c;
  }

  // The resident loop's batch: the launches of `n` whole iterations queued back to back on the stream, their
  // counts on the device; then one copy of the state block comes back.
  void resident_batch(const ResidentCapacity& cap, const std::vector<uint32_t>& init, uint32_t n, uint32_t* loop) {
    buf_[GDMR_BUF_LOOP].upload(std::span<const uint32_t>(init));
    if (claims_dirty_) {
      GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_MIS_CLAIM].data(), 0, buf_[GDMR_BUF_MIS_CLAIM].size()));
      GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_WIN_AT].data(), 0, buf_[GDMR_BUF_WIN_AT].size()));
      claims_dirty_ = false;
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (cap.triangles <= block_loop_max_triangles()) {
      launch_block_loop(n);
    } else {
      const uint64_t cand_cap = buf_[GDMR_BUF_CANDS].size() / 56;
      // Grids per slot, bounded by what the slot can hold this batch and by what the GPU runs at once.
      const unsigned grid[GDMR_NUM_SLOTS] = {grid_for(cap.triangles, 128), grid_for(cap.triangles, 128),
                                             grid_for(cand_cap, 128),     grid_for(gpu_scan_tiles(cap.triangles), 1),
                                             grid_for(cap.winners, 128),  grid_for(cap.work, 128)};
      for (uint32_t i = 0; i < n; ++i) {
        PassArgs a = args(0);
        resident_launches(a.p, [&](const ResidentStep& s, const PassParams& q) {
          a.p = q;
          const bool pass = s.kind == ResidentStep::Kind::kPass;
          launch_counted(kernel_of(s), a, pass ? grid[s.slot] : 1, s.kind != ResidentStep::Kind::kPlan);
        });
      }
    }
    while_device_runs();
    buf_[GDMR_BUF_LOOP].download_bytes(loop, 4 * size_t(GDMR_LOOP_WORDS(n)));
    host_time("host: resident launches + wait", t0);
    if (profiler_) profiler_->collect(profile_);
  }

  // Batches that can reach at most this many triangles run in one block (launch_block_loop); the launch per pass
  // costs more than such a pass does. GDMR_CUDA_BLOCK_LOOP_TRIANGLES sets it (0: never), for the tests and the
  // benchmarks that look for the crossover.
  static uint64_t block_loop_max_triangles() {
    const char* e = std::getenv("GDMR_CUDA_BLOCK_LOOP_TRIANGLES");
    return e && *e ? std::strtoull(e, nullptr, 10) : uint64_t(8192);
  }
  // The `n` iterations of a resident batch as one launch (cuda::BlockLoopArgs): the plan of one iteration as
  // resident_launches gives it; the host's epoch then advances as n iterations of launches would have taken it.
  void launch_block_loop(uint32_t n) {
    if (n == 0) return;
    cuda::BlockLoopArgs b;
    b.iterations = n;
    b.epoch_base = epoch_;
    resident_launches(args(0).p, [&](const ResidentStep& s, const PassParams& q) {
      if (b.steps == cuda::kBlockLoopMaxSteps) throw std::logic_error("cuda backend: a resident iteration has too many steps for one block");
      if (b.steps == 0) {
        b.a = args(0);
        b.a.p = q;
        b.a.p.flags &= ~uint32_t(GDMR_PF_SWAP_WORK);
      }
      const bool plan = s.kind == ResidentStep::Kind::kPlan;
      // Steps before the iteration's first new epoch (its first plan step) read no epoch.
      b.step[b.steps++] = {static_cast<uint8_t>(kernel_of(s)), static_cast<uint8_t>(plan ? s.plan : s.slot),
                           static_cast<uint8_t>((q.flags & GDMR_PF_SWAP_WORK) ? 1 : 0),
                           static_cast<uint8_t>(q.epoch > b.epoch_base ? q.epoch - b.epoch_base : 0)};
    });
    b.epochs = epoch_ - b.epoch_base;
    epoch_ += (n - 1) * b.epochs;  // the epochs the other n - 1 iterations use on the device
    kernels_in_step_ = "resident_block";
    if (profiler_) profiler_->begin("resident_block");
    const cudaError_t err = cuda::launch_resident_block(b);
    if (err != cudaSuccess) throw CudaError("launching resident_block", err);
    if (profiler_) profiler_->end();
  }

  // With --profile, host-side time of the resident loop and of buffer growth, listed beside the kernels.
  void host_time(const char* name, std::chrono::steady_clock::time_point t0) {
    if (profiler_) profile_.add_host_time(name, t0);
  }

 private:
  PassArgs args(uint32_t n) const {
    PassArgs a;
    for (uint32_t b = 0; b < GDMR_NUM_BUFFERS; ++b) a.buf[b] = buf_[b].data();
    a.p = params_;
    a.p.n = n;
    a.p.num_triangles = nt_;
    a.p.num_vertices = nv_;
    a.p.cand_capacity = static_cast<uint32_t>(std::min<size_t>(buf_[GDMR_BUF_CANDS].size() / 56, UINT32_MAX));
    a.p.fp_capacity = static_cast<uint32_t>(std::min<size_t>(buf_[GDMR_BUF_FOOTPRINT].size() / 4, UINT32_MAX));
    return a;
  }

  // Blocks for `items` (of `per_block` each), capped at what the device keeps resident at once: the kernels'
  // grid-stride loops cover the rest.
  unsigned grid_for(uint64_t items, uint64_t per_block) const {
    const uint64_t want = std::max<uint64_t>((items + per_block - 1) / per_block, 1);
    return static_cast<unsigned>(std::min<uint64_t>(want, uint64_t(prop_.multiProcessorCount) * 16));
  }

  // The kernel of a pass name the shared flow and the resident plan use: kernels are named as the shaders
  // (cuda::kernel_name), so the name table is that one, searched (no allocation on the launch path).
  static Kernel kernel_of(const char* pass) {
    for (int k = 0; k < static_cast<int>(Kernel::kCount); ++k)
      if (std::strcmp(cuda::kernel_name(static_cast<Kernel>(k)), pass) == 0) return static_cast<Kernel>(k);
    throw std::logic_error(std::string("cuda backend: no kernel for pass ") + pass);
  }
  // The kernel of a step of the resident plan.
  static Kernel kernel_of(const ResidentStep& s) {
    switch (s.kind) {
      case ResidentStep::Kind::kPlan: return Kernel::kLoopPlan;
      case ResidentStep::Kind::kScanTiles: return Kernel::kScanTiles;
      case ResidentStep::Kind::kPass: break;
    }
    return kernel_of(s.pass);
  }

  // Launches a kernel (blocks == 0: one thread per args.p.n item), noting it for error messages and the profile.
  void launch_counted(Kernel k, const PassArgs& a, unsigned blocks, bool profiled) {
    const char* kernel = cuda::kernel_name(k);
    if (kernels_in_step_.find(kernel) == std::string::npos)
      kernels_in_step_.append(kernels_in_step_.empty() ? "" : ", ").append(kernel);
    if (profiler_ && profiled) profiler_->begin(cuda::kernel_name(k));
    const cudaError_t err = blocks ? cuda::launch_grid(k, a, blocks) : cuda::launch(k, a);
    if (err != cudaSuccess) throw CudaError(std::string("launching ") + cuda::kernel_name(k), err);
    if (profiler_ && profiled) profiler_->end();
  }

  int device_ = 0;
  cudaDeviceProp prop_{};
  std::unique_ptr<CudaProfiler> profiler_;
  PassProfiles profile_;
  CudaBuffer buf_[GDMR_NUM_BUFFERS];
  CudaStaging staging_;      // pinned slots of the mesh transfers
  uint64_t peak_bytes_ = 0;  // the most device memory held at once since load, transient copies included
  std::string kernels_in_step_;  // kernels the running pass has launched, for error messages
};

}  // namespace

std::unique_ptr<CudaBackendApi> make_cuda_backend_api(const CudaBackendOptions& opt) {
  return std::make_unique<CudaBackend>(opt);
}

std::unique_ptr<Backend> make_cuda_backend(int device) {
  CudaBackendOptions opt;
  opt.device = device;
  return make_cuda_backend_api(opt);
}

}  // namespace gdmr
