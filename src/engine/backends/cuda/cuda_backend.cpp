// The host half of the CUDA backend, mirroring VulkanBackend (backends/vulkan/vk_backend.cpp) step for step:
// the same buffer sizes and growth, the same epochs, the same counters read after each pass, candidates
// downloaded straight into the CandidateSet, winners uploaded as 4-uint records with slots in the serial
// reference's order, flips in rounds until no queued edge is flippable.
#include "backends/cuda/cuda_backend.h"

#include <cuda_runtime_api.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>

#include "backends/cuda/cuda_buffer.h"
#include "backends/cuda/cuda_check.h"
#include "backends/cuda/cuda_pass.h"
#include "backends/cuda/cuda_profiler.h"
#include "backends/cuda/cuda_staging.h"
#include "core/error.h"
#include "refine/gpu_host.h"
#include "refine/mis.h"
#include "refine/segment_rules.h"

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

using Counters = GpuCounters;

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

class CudaBackend final : public CudaBackendApi {
 public:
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

  void load_impl(Mesh& mesh, const RefineOptions& opt) {
    check_gpu_coordinate_range(mesh, "cuda");
    nv_ = mesh.num_vertices();
    nt_ = mesh.num_triangles();
    ns_ = static_cast<uint32_t>(mesh.segments.size());
    for (uint32_t b = 0; b < GDMR_NUM_BUFFERS; ++b) {
      const size_t bytes = kGpuBuffers[b].bytes * gpu_initial_count(b, mesh, opt);
      buf_[b] = CudaBuffer();  // free the previous mesh's buffer before allocating this one's
      buf_[b] = CudaBuffer(bytes, kGpuBuffers[b].name);  // zero-filled: stamps start at epoch 0
    }
    peak_bytes_ = device_bytes();
    gpu_upload_mesh(mesh, [&](uint64_t total) -> CudaStaging& { return staging(total); },
                    [&](const GpuArrayTransfer& a) { buf_[a.buffer].upload_bytes(a.host, a.bytes); });
    if (ns_) {
      buf_[GDMR_BUF_SEGMENTS].upload(std::span<const Segment>(mesh.segments));
      const std::vector<uint32_t> flags = small_angle_flags(mesh, opt.shell_angle_deg);
      buf_[GDMR_BUF_SEG_FLAGS].upload(std::span<const uint32_t>(flags));
    }
    if (!mesh.regions.empty()) {
      const std::vector<Vec2> regions = gpu_region_table(mesh);
      buf_[GDMR_BUF_REGIONS].upload(std::span<const Vec2>(regions));
    }
    if (opt.sizing) buf_[GDMR_BUF_SIZING].upload(std::span<const double>(opt.sizing->data()));
    work_count_ = 0;
    epoch_ = 0;
    claims_dirty_ = false;  // CudaBuffer zero-fills: mis_claim and win_at start clean
    growth_ = ResidentGrowth{};
    params_ = PassParams{};
    set_rule_params(params_, opt);
    params_.num_segments = ns_;
  }

  // The Backend passes, each inside step() so that any CUDA error names the pass and its kernels.
  void load(Mesh& mesh, const RefineOptions& opt) override { step("load", [&] { load_impl(mesh, opt); }); }
  void classify_segments(CandidateSet& out) override {
    step("classify_segments", [&] { run_classify(Kernel::kClassifySegments, &out, false); });
  }
  TriangleCensus classify_triangles(CandidateSet& out) override {
    return step("classify_triangles", [&] { return census_of(run_classify(Kernel::kClassifyTriangles, &out, true)); });
  }
  TriangleCensus census() override {
    return step("census", [&] { return census_of(run_classify(Kernel::kCount, nullptr, true)); });
  }
  void insert(const CandidateSet& set, std::span<const uint32_t> winners) override {
    step("insert", [&] { insert_impl(set, winners); });
  }
  // The claim passes on the candidates the last classify left on the device; only the winners' indices come back.
  bool select_on_device(const CandidateSet& set, std::vector<uint32_t>& winners) override {
    return step("select_on_device", [&] {
      winners.clear();
      const uint32_t n = static_cast<uint32_t>(set.cands.size());
      if (n == 0) return true;
      ensure(GDMR_BUF_WINNERS, size_t(4) * n);
      GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_MIS_CLAIM].data(), 0, size_t(8) * nt_));
      claims_dirty_ = true;  // the claims stay (the resident loop expects clean ones)
      clear_counters();
      const PassArgs a = args(n);
      run(Kernel::kMisClaim, a);
      run(Kernel::kMisCheck, a);
      const Counters c = read_counters();
      winners.resize(c.v[GDMR_CNT_MIS_WINNERS]);
      if (!winners.empty()) buf_[GDMR_BUF_WINNERS].download(std::span<uint32_t>(winners));
      ClaimMis::order_winners(set, winners);
      return true;
    });
  }
  uint64_t flip() override { return step("flip", [&] { return flip_impl(); }); }
  void fetch(Mesh& out) override {
    step("fetch", [&] {
      const auto t0 = std::chrono::steady_clock::now();
      fetch_impl(out);
      host_time("host: fetch (host arrays + download)", t0);
    });
  }
  bool run_resident(uint32_t iterations, uint64_t room, double stop, ResidentBatch& out) override {
    step("resident loop", [&] { resident_impl(iterations, room, stop, out); });
    return true;
  }

  // The GPU-resident loop, as the Vulkan backend's: the launches of up to `iterations` whole iterations
  // (resident_iteration_steps(), refine/gpu_host.h) are queued back to back on the stream, their counts on the
  // device; then one copy of the state block comes back, and the host acts on a halt and launches again.
  void resident_impl(uint32_t iterations, uint64_t room, double stop, ResidentBatch& out) {
    run_resident_batches(*this, iterations, room, stop, growth_, out,
                         [&](const ResidentCapacity& cap, const std::vector<uint32_t>& init, uint32_t n, uint32_t* loop) {
      buf_[GDMR_BUF_LOOP].upload(std::span<const uint32_t>(init));
      if (claims_dirty_) {
        GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_MIS_CLAIM].data(), 0, buf_[GDMR_BUF_MIS_CLAIM].size()));
        GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_WIN_AT].data(), 0, buf_[GDMR_BUF_WIN_AT].size()));
        claims_dirty_ = false;
      }
      const uint64_t cand_cap = buf_[GDMR_BUF_CANDS].size() / 56;
      // Grids per slot, bounded by what the slot can hold this batch and by what the GPU runs at once.
      const unsigned grid[GDMR_NUM_SLOTS] = {grid_for(cap.triangles, 128), grid_for(cap.triangles, 128),
                                             grid_for(cand_cap, 128),     grid_for(gpu_scan_tiles(cap.triangles), 1),
                                             grid_for(cap.winners, 128),  grid_for(cap.work, 128)};
      const auto t0 = std::chrono::steady_clock::now();
      for (uint32_t i = 0; i < n; ++i) launch_resident_iteration(grid);
      buf_[GDMR_BUF_LOOP].download_bytes(loop, 4 * size_t(GDMR_LOOP_WORDS(n)));
      host_time("host: resident launches + wait", t0);
      if (profiler_) profiler_->collect(profile_);
    });
  }


  void insert_impl(const CandidateSet& set, std::span<const uint32_t> winners) {
    if (winners.empty()) return;
    std::vector<uint32_t> rec;
    const uint32_t nt = winner_records(set, winners, nv_, nt_, rec);
    const uint32_t w = static_cast<uint32_t>(winners.size());
    reserve(nv_ + w, nt);
    ensure(GDMR_BUF_WINNERS, rec.size() * 4);
    ensure(GDMR_BUF_WORK_OUT, size_t(6) * w * 4);
    buf_[GDMR_BUF_WINNERS].upload(std::span<const uint32_t>(rec));
    PassArgs a = args(w);
    a.p.epoch = ++epoch_;
    a.p.work_capacity = static_cast<uint32_t>(buf_[GDMR_BUF_WORK_OUT].size() / 4);
    clear_counters();
    run(Kernel::kInsert, a);
    run(Kernel::kInsertLink, a);
    nv_ += w;
    nt_ = nt;
    const Counters c = read_counters();
    c.check_work_list("insert");
    swap_work(c.v[GDMR_CNT_WORK_OUT]);
  }

  uint64_t flip_impl() {
    uint64_t flips = 0;
    while (work_count_ > 0) {
      ensure(GDMR_BUF_WORK_OUT, size_t(4) * work_count_ * 4);
      ensure(GDMR_BUF_WORK_FLAG, size_t(work_count_) * 4);
      PassArgs a = args(work_count_);
      a.p.epoch = ++epoch_;
      a.p.work_capacity = static_cast<uint32_t>(buf_[GDMR_BUF_WORK_OUT].size() / 4);
      clear_counters();
      run(Kernel::kFlipMark, a);
      run(Kernel::kFlipApply, a);
      run(Kernel::kFlipLink, a);
      const Counters c = read_counters();
      c.check_work_list("flip");
      flips += c.v[GDMR_CNT_FLIPS];
      if (c.v[GDMR_CNT_FLIPPABLE] == 0) {
        work_count_ = 0;
        break;
      }
      swap_work(c.v[GDMR_CNT_WORK_OUT]);
    }
    return flips;
  }

  // The mesh into host memory: the arrays sized on several threads, then the chunked, overlapped copies through
  // the pinned slots (refine/gpu_host.h); small meshes with plain copies.
  void fetch_impl(Mesh& out) {
    gpu_fetch_mesh(out, nv_, nt_, [&](uint64_t total) -> CudaStaging& { return staging(total); },
                   [&](const GpuArrayTransfer& a) { buf_[a.buffer].download_bytes(a.host, a.bytes); });
  }
  // The pinned slots, prepared for transfers of `total` bytes.
  CudaStaging& staging(uint64_t total) {
    staging_.prepare(total);
    staging_.bind(buf_);
    return staging_;
  }

  uint32_t num_triangles() const override { return nt_; }
  uint32_t num_vertices() const override { return nv_; }

  // For the resident loop's host side shared with Vulkan (refine/gpu_host.h reserve_resident, resident_outcome).
  uint64_t buffer_bytes(uint32_t b) const { return buf_[b].size(); }
  void set_counts(uint32_t nt, uint32_t nv) {
    nt_ = nt;
    nv_ = nv;
  }
  void mark_claims_dirty() { claims_dirty_ = true; }
  uint64_t max_dispatch_items() const { return UINT64_MAX; }  // grid-stride kernels: any count

  std::vector<CudaPassProfile> profile() const override { return profile_.longest_first(); }

  uint64_t device_bytes() const override {
    uint64_t total = 0;
    for (const auto& b : buf_) total += b.size();
    return total;
  }
  uint64_t peak_device_bytes() const override { return std::max(peak_bytes_, device_bytes()); }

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

  // Grows buffer b to at least `bytes` (exactly, or by 1.5x: refine/gpu_transfer.h gpu_reserve). Scratch buffers
  // (gpu_buffer_preserved) come fresh and zero-filled, the old one freed first; a mesh array is copied on its own,
  // only its old block held beside the new one (counted in the peak).
  void ensure(uint32_t b, size_t bytes, bool exact = false) {
    if (buf_[b].size() >= bytes) return;
    const auto t0 = std::chrono::steady_clock::now();
    const bool keep = gpu_buffer_preserved(b, work_count_);
    const size_t old = buf_[b].size();
    buf_[b].grow(exact ? bytes : std::max<size_t>(bytes, old + old / 2), keep);
    peak_bytes_ = std::max(peak_bytes_, device_bytes() + (keep ? old : 0));
    host_time("host: buffer growth", t0);
  }
  // A scratch pool holding more than twice `bytes` is replaced by a zero-filled block of `bytes`.
  void shrink_scratch(uint32_t b, size_t bytes) {
    if (buf_[b].size() <= 2 * bytes) return;
    buf_[b] = CudaBuffer();
    buf_[b] = CudaBuffer(bytes, kGpuBuffers[b].name);
  }
  void reserve(uint32_t vertices, uint32_t triangles, bool exact = false) { gpu_reserve(*this, vertices, triangles, exact); }
  // The lists trade places: what this pass queued is what the next one reads (the next launch carries the new
  // pointers, so nothing else needs updating).
  void swap_work(uint32_t count) {
    std::swap(buf_[GDMR_BUF_WORK_IN], buf_[GDMR_BUF_WORK_OUT]);
    work_count_ = count;
  }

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

  void run(Kernel k, const PassArgs& a) {
    if (a.p.n > 0) launch_counted(k, a, 0, true);
  }
  void clear_counters() { GDMR_CUDA_CHECK(cudaMemset(buf_[GDMR_BUF_COUNTERS].data(), 0, 4 * GDMR_NUM_COUNTERS)); }
  // Waits for the pass (cudaMemcpy on the legacy stream follows every launch before it); a kernel that faulted
  // reports here.
  Counters read_counters() {
    Counters c;
    buf_[GDMR_BUF_COUNTERS].download_bytes(c.v, sizeof c.v);
    if (profiler_) profiler_->collect(profile_);
    return c;
  }

  // Runs a classify pass (kCount: none, the census only), re-running it after growing the candidate pools when
  // they overflowed, and downloads the candidates and their footprints into `out`. With `with_census`, the census
  // kernel runs first, as in the Vulkan backend's submit.
  Counters run_classify(Kernel pass, CandidateSet* out, bool with_census) {
    for (;;) {
      PassArgs a = args(nt_);
      a.p.epoch = ++epoch_;
      clear_counters();
      if (with_census) run(Kernel::kCensus, a);
      if (pass != Kernel::kCount) run(pass, a);
      const Counters c = read_counters();
      if (c.pools_overflowed()) {
        ensure(GDMR_BUF_CANDS, size_t(56) * c.v[GDMR_CNT_CANDS] + 56);
        ensure(GDMR_BUF_FOOTPRINT, size_t(4) * c.v[GDMR_CNT_FOOTPRINT] + 4);
        continue;
      }
      if (out)
        append_candidates(*out, c, [&](std::span<Candidate> cands, std::span<uint32_t> fp) {
          buf_[GDMR_BUF_CANDS].download(cands);
          buf_[GDMR_BUF_FOOTPRINT].download(fp);
        });
      return c;
    }
  }

  TriangleCensus census_of(const Counters& c) const { return census_from_counters(c, nt_); }

 private:
  // Blocks for `items` (of `per_block` each), capped at what the device keeps resident at once: the kernels'
  // grid-stride loops cover the rest.
  unsigned grid_for(uint64_t items, uint64_t per_block) const {
    const uint64_t want = std::max<uint64_t>((items + per_block - 1) / per_block, 1);
    return static_cast<unsigned>(std::min<uint64_t>(want, uint64_t(prop_.multiProcessorCount) * 16));
  }

  void launch_resident_iteration(const unsigned (&grid)[GDMR_NUM_SLOTS]) {
    static const std::map<std::string, Kernel> kernels = {
        {"classify_segments", Kernel::kClassifySegments}, {"census", Kernel::kCensus},
        {"classify_triangles", Kernel::kClassifyTriangles}, {"mis_claim", Kernel::kMisClaim},
        {"mis_check", Kernel::kMisCheck}, {"scan_reduce", Kernel::kScanReduce}, {"scan_emit", Kernel::kScanEmit},
        {"insert", Kernel::kInsert}, {"insert_link", Kernel::kInsertLink}, {"flip_mark", Kernel::kFlipMark},
        {"flip_apply", Kernel::kFlipApply}, {"flip_link", Kernel::kFlipLink}};
    PassArgs a = args(0);
    a.p.flags |= GDMR_PF_RESIDENT;
    a.p.work_capacity = static_cast<uint32_t>(std::min(buf_[GDMR_BUF_WORK_IN].size(), buf_[GDMR_BUF_WORK_OUT].size()) / 4);
    for (const ResidentStep& s : resident_iteration_steps()) {
      if (s.new_epoch) a.p.epoch = ++epoch_;
      PassArgs q = a;
      switch (s.kind) {
        case ResidentStep::Kind::kPlan:
          q.p.n = s.plan;
          launch_counted(Kernel::kLoopPlan, q, 1, false);
          break;
        case ResidentStep::Kind::kScanTiles: launch_counted(Kernel::kScanTiles, q, 1, true); break;
        case ResidentStep::Kind::kPass:
          q.p.base = s.slot;
          if (s.round % 2 == 1) q.p.flags |= GDMR_PF_SWAP_WORK;
          launch_counted(kernels.at(s.pass), q, grid[s.slot], true);
          break;
      }
    }
  }
  // With --profile, host-side time of the resident loop and of buffer growth, listed beside the kernels.
  void host_time(const char* name, std::chrono::steady_clock::time_point t0) {
    if (profiler_) profile_.add_host_time(name, t0);
  }
  // Launches a kernel (blocks == 0: one thread per args.p.n item), noting it for error messages and the profile.
  void launch_counted(Kernel k, const PassArgs& a, unsigned blocks, bool profiled) {
    const std::string kernel = cuda::kernel_name(k);
    if (kernels_in_step_.find(kernel) == std::string::npos)
      kernels_in_step_ += (kernels_in_step_.empty() ? "" : ", ") + kernel;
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
  CudaStaging staging_;     // pinned slots of the mesh transfers
  uint64_t peak_bytes_ = 0;  // the most device memory held at once since load, transient copies included
  PassParams params_;
  uint32_t nv_ = 0, nt_ = 0, ns_ = 0, epoch_ = 0, work_count_ = 0;
  bool claims_dirty_ = false;  // mis_claim / win_at hold marks the resident loop must clear first
  ResidentGrowth growth_;      // how fast the mesh grew in the resident loop's last batch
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
