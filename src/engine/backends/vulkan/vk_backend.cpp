#include "backends/vulkan/vk_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string_view>

#include "backends/vulkan/vk_buffer.h"
#include "backends/vulkan/vk_buffer_set.h"
#include "backends/vulkan/vk_check.h"
#include "backends/vulkan/vk_context.h"
#include "backends/vulkan/vk_pass_log.h"
#include "backends/vulkan/vk_staging_slots.h"
#include "gdmr_shaders.h"
#include "refine/gpu_backend_flow.h"

namespace gdmr {
namespace {

// The push-constant block of every pass: mirrors `PassParams` in shaders/mesh.glsl.
struct PassParams {
  uint64_t table = 0;
  double ratio_bound2 = INFINITY, off_constant = 0, lens = 0;  // refine/rule_params.h
  double max_area = -1;
  uint32_t n = 0, epoch = 0, num_triangles = 0, num_vertices = 0, num_segments = 0, flags = 0;
  uint32_t cand_capacity = 0, fp_capacity = 0, work_capacity = 0, base = 0;
};
static_assert(sizeof(PassParams) == 80, "PassParams must match shaders/mesh.glsl");

class VulkanBackend final : public GpuBackendFlow<VulkanBackend, VulkanBackendApi, PassParams> {
 public:
  // mis_claim and win_at start undefined: the first resident batch clears them.
  static constexpr bool kClaimsStartDirty = true;

  explicit VulkanBackend(const VulkanBackendOptions& opt) : opt_(opt) {
    if (opt.context) {
      ctx_ = opt.context;
    } else {
      VkContextOptions co;
      co.device_index = opt.device_index;
      owned_ctx_ = VkContext::create(co);
      ctx_ = owned_ctx_.get();
    }
    for (const char* name : {"classify_segments", "classify_triangles", "census", "insert", "insert_link",
                             "flip_mark", "flip_apply", "flip_link", "mis_claim", "mis_check", "loop_plan",
                             "scan_reduce", "scan_tiles", "scan_emit"})
      pipelines_[name] = std::make_unique<ComputePipeline>(*ctx_, shader_spirv(name), sizeof(PassParams), name);
    if (opt.profile) {
      log_.enable_profiling(*ctx_);
      buf_.set_timer([this](const char* name, std::chrono::steady_clock::time_point t0) { log_.host_time(name, t0); });
    }
    // Candidates and footprints come back every iteration (hundreds of MiB at tens of millions of triangles):
    // a larger staging buffer on a real GPU means fewer chunked submits per download.
    if (!ctx_->is_cpu()) ctx_->set_staging_bytes(VkDeviceSize(256) << 20);
  }

  std::string name() const override { return "vulkan (" + ctx_->device_name() + ")"; }
  const VkContext& context() const override { return *ctx_; }
  std::vector<PassProfile> profile() const override { return log_.profile(); }
  VkBuffer buffer(uint32_t which) const override { return buf_[which].handle(); }
  VkDeviceAddress buffer_address(uint32_t which) const override { return buf_[which].device_address(); }
  uint64_t device_bytes() const override { return table_.size() + buf_.bytes(); }
  uint64_t peak_device_bytes() const override { return buf_.peak_bytes(); }

  // ---- The API calls of refine/gpu_backend_flow.h ----
  const char* api_name() const { return "vulkan"; }

  // Runs one Backend pass. A failure in a pass's own submit already names its GPU passes (record() below); any
  // other one gets the step and the passes submitted last (VkPassLog::rethrow_in_step).
  template <class F>
  auto step(const char* name, F&& body) -> decltype(body()) {
    try {
      return body();
    } catch (const VulkanError& e) {
      if (std::string(e.what()).find("[during pass ") != std::string::npos) throw;
      log_.rethrow_in_step(e, name);
    } catch (const LimitError&) {
      // A growth stopped half way (budget or device full): the buffers grown before it get their contents now,
      // so the mesh the run ends with is whole for whoever reads the buffers next (fetch, the viewer).
      flush_growth();
      throw;
    }
  }

  void create_buffers(const Mesh& mesh, const RefineOptions& opt) {
    table_ = VkBufferBox();
    buf_.reset(*ctx_, opt_.memory_budget, 8 * GDMR_NUM_BUFFERS);  // a reused backend frees the previous run's first
    for (uint32_t b = 0; b < GDMR_NUM_BUFFERS; ++b)
      buf_.create(b, kGpuBuffers[b].bytes * gpu_initial_count(b, mesh, opt), kGpuBuffers[b].name);
    for (uint32_t b : {GDMR_BUF_EDGE_CLAIM, GDMR_BUF_TRI_MARK, GDMR_BUF_FLIP_CLAIM}) buf_[b].fill(0);
    table_ = VkBufferBox(*ctx_, 8 * GDMR_NUM_BUFFERS, "buffer table");
    table_dirty_ = true;
  }
  // The staging slots, prepared for transfers of `total` bytes.
  VkStagingSlots& staging(uint64_t total) {
    if (!slots_) slots_ = std::make_unique<VkStagingSlots>(*ctx_);
    slots_->prepare(total);
    slots_->bind(buf_.data());
    return *slots_;
  }
  // Blocking copies; a buffer grown since the last pass gets its old contents first.
  void upload_bytes(uint32_t b, const void* src, uint64_t bytes) {
    flush_growth();
    buf_[b].upload_bytes(src, bytes);
  }
  void download_bytes(uint32_t b, void* dst, uint64_t bytes) {
    flush_growth();
    buf_[b].download_bytes(dst, bytes);
  }
  uint64_t buffer_bytes(uint32_t b) const { return buf_[b].size(); }
  uint64_t max_dispatch_items() const { return uint64_t(ctx_->limits().maxComputeWorkGroupCount[0]) * 128; }

  // Growth (VkBufferSet): the mesh arrays and a work list still being read keep their contents, the rest is
  // scratch; every change of a block re-uploads the address table before the next pass.
  void ensure(uint32_t b, uint64_t bytes, bool exact = false) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!buf_.ensure(b, bytes, gpu_buffer_preserved(b, work_count_), exact)) return;
    log_.host_time("host: buffer growth", t0);
    table_dirty_ = true;
  }
  void shrink_scratch(uint32_t b, uint64_t bytes) {
    if (buf_.shrink_scratch(b, bytes)) table_dirty_ = true;
  }
  void swap_work_lists() {
    buf_.swap(GDMR_BUF_WORK_IN, GDMR_BUF_WORK_OUT);
    table_dirty_ = true;
  }

  // One command buffer: zero the counters (and the claims), the passes with a barrier after each; then waits.
  void submit(const GpuSubmit& s) {
    sync_table();
    PassParams p = params(s.n);
    p.epoch = s.epoch;
    p.work_capacity = s.work_capacity;
    record([&](VkCommandBuffer cmd) {
      if (s.clear_mis_claims) vkCmdFillBuffer(cmd, buf_[GDMR_BUF_MIS_CLAIM].handle(), 0, VkDeviceSize(8) * nt_, 0);
      vkCmdFillBuffer(cmd, buf_[GDMR_BUF_COUNTERS].handle(), 0, 4 * GDMR_NUM_COUNTERS, 0);
      transfer_to_compute_barrier(cmd);  // also orders the claims' fill before the passes
      for (const char* pass : s.passes)
        if (pass) dispatch(cmd, pipeline(pass), pass, p);
    });
  }
  GpuCounters read_counters_impl() {
    GpuCounters c;
    buf_[GDMR_BUF_COUNTERS].download_bytes(c.v, sizeof c.v);
    return c;
  }

  // The resident loop's batch: one submit records `n` whole iterations with indirect dispatches (the device sizes
  // them), then copies the state block to the staging buffer, read here.
  void resident_batch(const ResidentCapacity& cap, const std::vector<uint32_t>& init, uint32_t n, uint32_t* loop) {
    // The host checks up front that the largest dispatch the device may ask for is allowed
    // (maxComputeWorkGroupCount; throws naming the pass when not).
    pipeline("classify_segments").groups_for(cap.triangles);
    pipeline("flip_mark").groups_for(cap.work);
    const VkDeviceSize loop_bytes = 4 * VkDeviceSize(GDMR_LOOP_WORDS(n));
    StagingBuffer& st = ctx_->staging();
    sync_table();
    const auto t0 = std::chrono::steady_clock::now();
    record([&](VkCommandBuffer cmd) {
      vkCmdUpdateBuffer(cmd, buf_[GDMR_BUF_LOOP].handle(), 0, 4 * init.size(), init.data());
      if (claims_dirty_) {
        vkCmdFillBuffer(cmd, buf_[GDMR_BUF_MIS_CLAIM].handle(), 0, VK_WHOLE_SIZE, 0);
        vkCmdFillBuffer(cmd, buf_[GDMR_BUF_WIN_AT].handle(), 0, VK_WHOLE_SIZE, 0);
      }
      transfer_to_compute_barrier(cmd);
      for (uint32_t i = 0; i < n; ++i) record_resident_iteration(cmd);
      compute_to_transfer_barrier(cmd);
      const VkBufferCopy region{0, 0, loop_bytes};
      vkCmdCopyBuffer(cmd, buf_[GDMR_BUF_LOOP].handle(), st.handle(), 1, &region);
      transfer_to_host_barrier(cmd);
    }, [&] { while_device_runs(); });
    claims_dirty_ = false;
    log_.host_time("host: resident record + submit + wait", t0);
    st.invalidate();
    std::memcpy(loop, st.mapped(), loop_bytes);
  }

  void host_time(const char* name, std::chrono::steady_clock::time_point t0) { log_.host_time(name, t0); }

 private:
  PassParams params(uint32_t n) const {
    PassParams p = params_;
    p.table = table_.device_address();
    p.n = n;
    p.num_triangles = nt_;
    p.num_vertices = nv_;
    p.cand_capacity = static_cast<uint32_t>(std::min<VkDeviceSize>(buf_[GDMR_BUF_CANDS].size() / 56, UINT32_MAX));
    p.fp_capacity = static_cast<uint32_t>(std::min<VkDeviceSize>(buf_[GDMR_BUF_FOOTPRINT].size() / 4, UINT32_MAX));
    return p;
  }

  void flush_growth() {
    const auto t0 = std::chrono::steady_clock::now();
    if (buf_.flush()) log_.host_time("host: buffer growth", t0);
  }
  void sync_table() {
    flush_growth();  // before anything reads the grown buffers (or the table upload's submit could overtake it)
    if (!table_dirty_) return;
    uint64_t addr[GDMR_NUM_BUFFERS];
    for (uint32_t b = 0; b < GDMR_NUM_BUFFERS; ++b) addr[b] = buf_[b].device_address();
    table_.upload_bytes(addr, sizeof addr);
    table_dirty_ = false;
  }

  // Records `body` into one submit and waits. A device loss or other Vulkan failure is re-thrown naming the
  // passes of that submit, so the user learns which pass failed.
  template <class F>
  void record(F&& body, const std::function<void()>& while_running = {}) {
    flush_growth();
    log_.new_submit();
    try {
      ctx_->submit_and_wait(
          [&](VkCommandBuffer cmd) {
            log_.reset(cmd);
            body(cmd);
          },
          while_running);
    } catch (const VulkanError& e) {
      log_.rethrow_in_submit(e);
    }
    log_.collect();
  }
  ComputePipeline& pipeline(std::string_view name) {
    const auto it = pipelines_.find(name);
    if (it == pipelines_.end()) throw std::logic_error("vulkan backend: no pipeline for pass " + std::string(name));
    return *it->second;
  }
  void dispatch(VkCommandBuffer cmd, ComputePipeline& pipe, const char* name, const PassParams& p) {
    if (p.n == 0) return;
    log_.begin(cmd, name);
    pipe.push(cmd, p);
    pipe.dispatch(cmd, pipe.groups_for(p.n));
    compute_barrier(cmd);
    log_.end(cmd, name);
  }

  void record_resident_iteration(VkCommandBuffer cmd) {
    resident_launches(params(0), [&](const ResidentStep& s, const PassParams& q) {
      const bool plan = s.kind == ResidentStep::Kind::kPlan;
      ComputePipeline& pipe = pipeline(plan ? "loop_plan" : s.pass);
      if (!plan) log_.begin(cmd, s.pass);
      pipe.push(cmd, q);
      if (s.kind == ResidentStep::Kind::kPass)
        pipe.dispatch_indirect(cmd, buf_[GDMR_BUF_LOOP].handle(), 16 * VkDeviceSize(s.slot));
      else
        pipe.dispatch(cmd, 1);
      compute_barrier(cmd);
      if (!plan) log_.end(cmd, s.pass);
    });
  }

  VulkanBackendOptions opt_;
  std::unique_ptr<VkContext> owned_ctx_;
  VkContext* ctx_ = nullptr;
  // Every pass, by shader name (std::less<>: looked up by a const char* without making a string, per dispatch).
  std::map<std::string, std::unique_ptr<ComputePipeline>, std::less<>> pipelines_;
  VkPassLog log_;  // the passes of the current submit (for error messages) and, with --profile, their times
  VkBufferSet buf_;  // the table buffers (GDMR_BUF_* order) and their growth
  std::unique_ptr<VkStagingSlots> slots_;  // the mesh transfers' staging slots
  VkBufferBox table_;
  bool table_dirty_ = true;
};

}  // namespace

std::unique_ptr<VulkanBackendApi> make_vulkan_backend(const VulkanBackendOptions& opt) {
  return std::make_unique<VulkanBackend>(opt);
}

}  // namespace gdmr
