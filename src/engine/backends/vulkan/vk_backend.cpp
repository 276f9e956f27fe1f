#include "backends/vulkan/vk_backend.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "backends/vulkan/vk_buffer.h"
#include "backends/vulkan/vk_buffer_set.h"
#include "backends/vulkan/vk_check.h"
#include "backends/vulkan/vk_context.h"
#include "backends/vulkan/vk_pass_log.h"
#include "backends/vulkan/vk_staging_slots.h"
#include "gdmr_shaders.h"
#include "refine/gpu_host.h"
#include "refine/mis.h"
#include "refine/segment_rules.h"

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

using Counters = GpuCounters;

class VulkanBackend final : public VulkanBackendApi {
 public:
  explicit VulkanBackend(const VulkanBackendOptions& opt) : opt_(opt) {
    if (opt.context) {
      ctx_ = opt.context;
    } else {
      VkContextOptions co;
      co.device_index = opt.device_index;
      owned_ctx_ = VkContext::create(co);
      ctx_ = owned_ctx_.get();
    }
    auto make = [&](const char* name) { return std::make_unique<ComputePipeline>(*ctx_, shader_spirv(name), sizeof(PassParams), name); };
    classify_segments_ = make("classify_segments");
    classify_triangles_ = make("classify_triangles");
    census_ = make("census");
    insert_ = make("insert");
    insert_link_ = make("insert_link");
    flip_mark_ = make("flip_mark");
    flip_apply_ = make("flip_apply");
    flip_link_ = make("flip_link");
    mis_claim_ = make("mis_claim");
    mis_check_ = make("mis_check");
    loop_plan_ = make("loop_plan");
    scan_reduce_ = make("scan_reduce");
    scan_tiles_ = make("scan_tiles");
    scan_emit_ = make("scan_emit");
    resident_passes_ = {{"classify_segments", classify_segments_.get()}, {"census", census_.get()},
                        {"classify_triangles", classify_triangles_.get()}, {"mis_claim", mis_claim_.get()},
                        {"mis_check", mis_check_.get()}, {"scan_reduce", scan_reduce_.get()},
                        {"scan_emit", scan_emit_.get()}, {"insert", insert_.get()},
                        {"insert_link", insert_link_.get()}, {"flip_mark", flip_mark_.get()},
                        {"flip_apply", flip_apply_.get()}, {"flip_link", flip_link_.get()}};
    if (opt.profile) log_.enable_profiling(*ctx_);
    // Candidates and footprints come back every iteration (hundreds of MiB at tens of millions of triangles):
    // a larger staging buffer on a real GPU means fewer chunked submits per download.
    if (!ctx_->is_cpu()) ctx_->set_staging_bytes(VkDeviceSize(256) << 20);
  }

  std::string name() const override { return "vulkan (" + ctx_->device_name() + ")"; }
  const VkContext& context() const override { return *ctx_; }

  void load_impl(Mesh& mesh, const RefineOptions& opt) {
    check_gpu_coordinate_range(mesh, "vulkan");
    nv_ = mesh.num_vertices();
    nt_ = mesh.num_triangles();
    ns_ = static_cast<uint32_t>(mesh.segments.size());
    table_ = VkBufferBox();
    buf_.reset(*ctx_, opt_.memory_budget, 8 * GDMR_NUM_BUFFERS);  // a reused backend frees the previous run's first
    for (uint32_t b = 0; b < GDMR_NUM_BUFFERS; ++b)
      buf_.create(b, kGpuBuffers[b].bytes * gpu_initial_count(b, mesh, opt), kGpuBuffers[b].name);
    gpu_upload_mesh(mesh, [&](uint64_t total) -> VkStagingSlots& { return staging_slots(total); },
                    [&](const GpuArrayTransfer& a) { buf_[a.buffer].upload_bytes(a.host, a.bytes); });
    if (ns_) {
      buf_[GDMR_BUF_SEGMENTS].upload(mesh.segments);
      buf_[GDMR_BUF_SEG_FLAGS].upload(small_angle_flags(mesh, opt.shell_angle_deg));
    }
    if (!mesh.regions.empty()) buf_[GDMR_BUF_REGIONS].upload(gpu_region_table(mesh));
    if (opt.sizing) buf_[GDMR_BUF_SIZING].upload(opt.sizing->data());
    for (uint32_t b : {GDMR_BUF_EDGE_CLAIM, GDMR_BUF_TRI_MARK, GDMR_BUF_FLIP_CLAIM}) buf_[b].fill(0);
    table_ = VkBufferBox(*ctx_, 8 * GDMR_NUM_BUFFERS, "buffer table");
    table_dirty_ = true;
    work_count_ = 0;
    epoch_ = 0;
    claims_dirty_ = true;  // mis_claim and win_at start undefined: the first resident batch clears them
    growth_ = ResidentGrowth{};
    params_ = PassParams{};
    set_rule_params(params_, opt);
    params_.num_segments = ns_;
  }

  // The Backend passes, each inside step() so that any Vulkan failure names the step it happened in.
  void load(Mesh& mesh, const RefineOptions& opt) override { step("load", [&] { load_impl(mesh, opt); }); }
  void classify_segments(CandidateSet& out) override {
    step("classify_segments", [&] { run_classify(classify_segments_.get(), "classify_segments", &out); });
  }
  TriangleCensus classify_triangles(CandidateSet& out) override {
    return step("classify_triangles",
                [&] { return census_of(run_classify(classify_triangles_.get(), "classify_triangles", &out, true)); });
  }
  TriangleCensus census() override {
    return step("census", [&] { return census_of(run_classify(nullptr, "", nullptr, true)); });
  }
  // The claim passes run on the candidates the last classify left in the device pools; only the winners' indices
  // come back (4 bytes each), put in key order here.
  bool select_on_device(const CandidateSet& set, std::vector<uint32_t>& winners) override {
    return step("select_on_device", [&] {
      winners.clear();
      const uint32_t n = static_cast<uint32_t>(set.cands.size());
      if (n == 0) return true;
      ensure(GDMR_BUF_WINNERS, VkDeviceSize(4) * n);
      sync_table();
      const PassParams p = params(n);
      claims_dirty_ = true;  // the claims stay (the resident loop expects clean ones)
      record([&](VkCommandBuffer cmd) {
        vkCmdFillBuffer(cmd, buf_[GDMR_BUF_MIS_CLAIM].handle(), 0, VkDeviceSize(8) * nt_, 0);
        clear_counters(cmd);  // its barrier also orders the fill above before the claims
        dispatch(cmd, *mis_claim_, "mis_claim", p);
        dispatch(cmd, *mis_check_, "mis_check", p);
      });
      const Counters c = read_counters();
      winners.resize(c.v[GDMR_CNT_MIS_WINNERS]);
      if (!winners.empty()) buf_[GDMR_BUF_WINNERS].download(winners);
      ClaimMis::order_winners(set, winners);
      return true;
    });
  }

  void insert(const CandidateSet& set, std::span<const uint32_t> winners) override {
    step("insert", [&] { insert_impl(set, winners); });
  }
  uint64_t flip() override { return step("flip", [&] { return flip_impl(); }); }
  void fetch(Mesh& out) override {
    step("fetch", [&] {
      const auto t0 = std::chrono::steady_clock::now();
      fetch_impl(out);
      log_.host_time("host: fetch (host arrays + download)", t0);
    });
  }
  bool run_resident(uint32_t iterations, uint64_t room, double stop, ResidentBatch& out) override {
    step("resident loop", [&] { resident_impl(iterations, room, stop, out); });
    return true;
  }

  // The GPU-resident loop: each submit records up to `iterations` whole iterations (resident_iteration_steps(),
  // refine/gpu_host.h) with indirect dispatches, then copies the state block to the staging buffer; the host reads
  // that block and, when the device halted the batch, grows buffers or finishes flips and submits again.
  void resident_impl(uint32_t iterations, uint64_t room, double stop, ResidentBatch& out) {
    run_resident_batches(*this, iterations, room, stop, growth_, out,
                         [&](const ResidentCapacity& cap, const std::vector<uint32_t>& init, uint32_t n, uint32_t* loop) {
      // The device sizes the dispatches, so the host checks up front that the largest it may ask for is allowed
      // (maxComputeWorkGroupCount; throws naming the pass when not).
      classify_segments_->groups_for(cap.triangles);
      flip_mark_->groups_for(cap.work);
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
      });
      claims_dirty_ = false;
      log_.host_time("host: resident record + submit + wait", t0);
      st.invalidate();
      std::memcpy(loop, st.mapped(), loop_bytes);
    });
  }


  void insert_impl(const CandidateSet& set, std::span<const uint32_t> winners) {
    if (winners.empty()) return;
    std::vector<uint32_t> rec;
    const uint32_t nt = winner_records(set, winners, nv_, nt_, rec);
    const uint32_t w = static_cast<uint32_t>(winners.size());
    reserve(nv_ + w, nt);
    ensure(GDMR_BUF_WINNERS, rec.size() * 4);
    ensure(GDMR_BUF_WORK_OUT, VkDeviceSize(6) * w * 4);
    flush_growth();
    buf_[GDMR_BUF_WINNERS].upload(rec);
    sync_table();
    PassParams p = params(w);
    p.epoch = ++epoch_;
    p.work_capacity = static_cast<uint32_t>(buf_[GDMR_BUF_WORK_OUT].size() / 4);
    record([&](VkCommandBuffer cmd) {
      clear_counters(cmd);
      dispatch(cmd, *insert_, "insert", p);
      dispatch(cmd, *insert_link_, "insert_link", p);
    });
    nv_ += w;
    nt_ = nt;
    const Counters c = read_counters();
    c.check_work_list("insert");
    swap_work(c.v[GDMR_CNT_WORK_OUT]);
  }

  uint64_t flip_impl() {
    uint64_t flips = 0;
    while (work_count_ > 0) {
      ensure(GDMR_BUF_WORK_OUT, VkDeviceSize(4) * work_count_ * 4);
      ensure(GDMR_BUF_WORK_FLAG, VkDeviceSize(work_count_) * 4);
      sync_table();
      PassParams p = params(work_count_);
      p.epoch = ++epoch_;
      p.work_capacity = static_cast<uint32_t>(buf_[GDMR_BUF_WORK_OUT].size() / 4);
      record([&](VkCommandBuffer cmd) {
        clear_counters(cmd);
        dispatch(cmd, *flip_mark_, "flip_mark", p);
        dispatch(cmd, *flip_apply_, "flip_apply", p);
        dispatch(cmd, *flip_link_, "flip_link", p);
      });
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
  // the staging slots (refine/gpu_host.h); small meshes through the context's staging buffer.
  void fetch_impl(Mesh& out) {
    flush_growth();
    gpu_fetch_mesh(out, nv_, nt_, [&](uint64_t total) -> VkStagingSlots& { return staging_slots(total); },
                   [&](const GpuArrayTransfer& a) { buf_[a.buffer].download_bytes(a.host, a.bytes); });
  }
  // The staging slots, prepared for transfers of `total` bytes.
  VkStagingSlots& staging_slots(uint64_t total) {
    if (!slots_) slots_ = std::make_unique<VkStagingSlots>(*ctx_);
    slots_->prepare(total);
    slots_->bind(buf_.data());
    return *slots_;
  }

  uint32_t num_triangles() const override { return nt_; }
  uint32_t num_vertices() const override { return nv_; }

  // For the resident loop's host side shared with CUDA (refine/gpu_host.h reserve_resident, resident_outcome).
  uint64_t buffer_bytes(uint32_t b) const { return buf_[b].size(); }
  void set_counts(uint32_t nt, uint32_t nv) {
    nt_ = nt;
    nv_ = nv;
  }
  void mark_claims_dirty() { claims_dirty_ = true; }
  uint64_t max_dispatch_items() const { return uint64_t(ctx_->limits().maxComputeWorkGroupCount[0]) * 128; }

  std::vector<PassProfile> profile() const override { return log_.profile(); }

  VkBuffer buffer(uint32_t which) const override { return buf_[which].handle(); }
  VkDeviceAddress buffer_address(uint32_t which) const override { return buf_[which].device_address(); }

  uint64_t device_bytes() const override { return table_.size() + buf_.bytes(); }
  uint64_t peak_device_bytes() const override { return buf_.peak_bytes(); }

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

  // Growth (VkBufferSet): the mesh arrays and a work list still being read keep their contents, the rest is
  // scratch; every change of a block re-uploads the address table before the next pass.
  void ensure(uint32_t b, VkDeviceSize bytes, bool exact = false) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!buf_.ensure(b, bytes, gpu_buffer_preserved(b, work_count_), exact)) return;
    log_.host_time("host: buffer growth", t0);
    table_dirty_ = true;
  }
  void shrink_scratch(uint32_t b, VkDeviceSize bytes) {
    if (buf_.shrink_scratch(b, bytes)) table_dirty_ = true;
  }
  void flush_growth() {
    const auto t0 = std::chrono::steady_clock::now();
    if (buf_.flush()) log_.host_time("host: buffer growth", t0);
  }
  void reserve(uint32_t vertices, uint32_t triangles, bool exact = false) { gpu_reserve(*this, vertices, triangles, exact); }
  void sync_table() {
    flush_growth();  // before anything reads the grown buffers (or the table upload's submit could overtake it)
    if (!table_dirty_) return;
    uint64_t addr[GDMR_NUM_BUFFERS];
    for (uint32_t b = 0; b < GDMR_NUM_BUFFERS; ++b) addr[b] = buf_[b].device_address();
    table_.upload_bytes(addr, sizeof addr);
    table_dirty_ = false;
  }
  void swap_work(uint32_t count) {
    buf_.swap(GDMR_BUF_WORK_IN, GDMR_BUF_WORK_OUT);
    table_dirty_ = true;
    work_count_ = count;
  }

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

  // Records `body` into one submit and waits. A device loss or other Vulkan failure is re-thrown naming the
  // passes of that submit, so the user learns which pass failed.
  template <class F>
  void record(F&& body) {
    flush_growth();
    log_.new_submit();
    try {
      ctx_->submit_and_wait([&](VkCommandBuffer cmd) {
        log_.reset(cmd);
        body(cmd);
      });
    } catch (const VulkanError& e) {
      log_.rethrow_in_submit(e);
    }
    log_.collect();
  }
  void clear_counters(VkCommandBuffer cmd) {
    vkCmdFillBuffer(cmd, buf_[GDMR_BUF_COUNTERS].handle(), 0, 4 * GDMR_NUM_COUNTERS, 0);
    transfer_to_compute_barrier(cmd);
  }
  void dispatch(VkCommandBuffer cmd, ComputePipeline& pipe, const char* name, const PassParams& p) {
    if (p.n == 0) return;
    log_.begin(cmd, name);
    pipe.push(cmd, p);
    pipe.dispatch(cmd, pipe.groups_for(p.n));
    compute_barrier(cmd);
    log_.end(cmd, name);
  }
  Counters read_counters() {
    Counters c;
    buf_[GDMR_BUF_COUNTERS].download_bytes(c.v, sizeof c.v);
    return c;
  }

  // Runs a classify pass (re-running it after growing the candidate pools when they overflowed) and downloads
  // the candidates and their footprints into `out`.
  // With `with_census`, census.comp runs in the same submit.
  Counters run_classify(ComputePipeline* pipe, const char* name, CandidateSet* out, bool with_census = false) {
    for (;;) {
      sync_table();
      PassParams p = params(nt_);
      p.epoch = ++epoch_;
      record([&](VkCommandBuffer cmd) {
        clear_counters(cmd);
        if (with_census) dispatch(cmd, *census_, "census", p);
        if (pipe) dispatch(cmd, *pipe, name, p);
      });
      Counters c = read_counters();
      if (c.pools_overflowed()) {
        ensure(GDMR_BUF_CANDS, VkDeviceSize(56) * c.v[GDMR_CNT_CANDS] + 56);
        ensure(GDMR_BUF_FOOTPRINT, VkDeviceSize(4) * c.v[GDMR_CNT_FOOTPRINT] + 4);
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

  void record_resident_iteration(VkCommandBuffer cmd) {
    PassParams p = params(0);
    p.flags |= GDMR_PF_RESIDENT;
    p.work_capacity = static_cast<uint32_t>(
        std::min({buf_[GDMR_BUF_WORK_IN].size(), buf_[GDMR_BUF_WORK_OUT].size()}) / 4);
    for (const ResidentStep& s : resident_iteration_steps()) {
      if (s.new_epoch) p.epoch = ++epoch_;
      PassParams q = p;
      switch (s.kind) {
        case ResidentStep::Kind::kPlan:
          q.n = s.plan;
          loop_plan_->push(cmd, q);
          loop_plan_->dispatch(cmd, 1);
          compute_barrier(cmd);
          break;
        case ResidentStep::Kind::kScanTiles:
          log_.begin(cmd, s.pass);
          scan_tiles_->push(cmd, q);
          scan_tiles_->dispatch(cmd, 1);
          compute_barrier(cmd);
          log_.end(cmd, s.pass);
          break;
        case ResidentStep::Kind::kPass: {
          ComputePipeline* pipe = resident_passes_.at(s.pass);
          q.base = s.slot;
          if (s.round % 2 == 1) q.flags |= GDMR_PF_SWAP_WORK;
          log_.begin(cmd, s.pass);
          pipe->push(cmd, q);
          pipe->dispatch_indirect(cmd, buf_[GDMR_BUF_LOOP].handle(), 16 * VkDeviceSize(s.slot));
          compute_barrier(cmd);
          log_.end(cmd, s.pass);
          break;
        }
      }
    }
  }

  VulkanBackendOptions opt_;
  std::unique_ptr<VkContext> owned_ctx_;
  VkContext* ctx_ = nullptr;
  std::unique_ptr<ComputePipeline> classify_segments_, classify_triangles_, census_, insert_, insert_link_, flip_mark_,
      flip_apply_, flip_link_, mis_claim_, mis_check_, loop_plan_, scan_reduce_, scan_tiles_, scan_emit_;
  std::map<std::string, ComputePipeline*> resident_passes_;  // the passes of resident_iteration_steps(), by name
  bool claims_dirty_ = false;  // mis_claim / win_at hold marks the resident loop must clear first
  ResidentGrowth growth_;      // how fast the mesh grew in the resident loop's last batch
  VkPassLog log_;  // the passes of the current submit (for error messages) and, with --profile, their times
  VkBufferSet buf_;  // the table buffers (GDMR_BUF_* order) and their growth
  std::unique_ptr<VkStagingSlots> slots_;  // the mesh transfers' staging slots
  VkBufferBox table_;
  bool table_dirty_ = true;
  PassParams params_;
  uint32_t nv_ = 0, nt_ = 0, ns_ = 0, epoch_ = 0, work_count_ = 0;
};

}  // namespace

std::unique_ptr<VulkanBackendApi> make_vulkan_backend(const VulkanBackendOptions& opt) {
  return std::make_unique<VulkanBackend>(opt);
}

}  // namespace gdmr
