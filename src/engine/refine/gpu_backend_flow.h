// The Backend passes of both GPU hosts, written once: what each pass submits, which pools it grows, which counters
// it reads and what it downloads. The Vulkan and CUDA hosts (backends/vulkan/vk_backend.cpp,
// backends/cuda/cuda_backend.cpp) derive from GpuBackendFlow<Host, Api, Params> and supply only the API calls:
//
//   api_name()                           "cuda" / "vulkan", for messages
//   step(name, body)                     runs body, naming the pass in any API error
//   create_buffers(mesh, opt)            the table buffers at their initial sizes (gpu_initial_count)
//   staging(total) -> slots&             the staging slots for a mesh transfer of `total` bytes (gpu_transfer.h)
//   upload_bytes(b, src, n), download_bytes(b, dst, n)   blocking copies into / out of table buffer b
//   ensure(b, bytes, exact), shrink_scratch(b, bytes), buffer_bytes(b), max_dispatch_items()
//   submit(const GpuSubmit&)             zero the counters (and the MIS claims when asked), run the named passes
//   read_counters_impl()                 waits for the passes, returns the COUNTERS buffer
//   swap_work_lists()                    WORK_IN and WORK_OUT trade places
//   resident_batch(cap, init, n, loop)   records / queues n resident iterations from `init`, block back into loop
//   host_time(name, t0)                  with --profile, host-side time listed beside the passes
//   kClaimsStartDirty                    whether mis_claim / win_at hold garbage after create_buffers
#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "gpu_fetch_ahead.h"
#include "gpu_host.h"
#include "mis.h"
#include "segment_rules.h"
#include "size_estimate.h"

namespace gdmr {

// One submit of host-driven passes (everything but the resident loop): the passes in order (null entries are
// skipped), each over `n` items, with the epoch and work-list capacity they read.
struct GpuSubmit {
  std::array<const char*, 3> passes{};
  uint32_t n = 0;
  uint32_t epoch = 0;
  uint32_t work_capacity = 0;
  bool clear_mis_claims = false;  // zero mis_claim for the current triangles first (device MIS)
};

template <class Host, class Api, class Params>
class GpuBackendFlow : public Api {
 public:
  void load(Mesh& mesh, const RefineOptions& opt) override {
    host().step("load", [&] { load_impl(mesh, opt); });
  }
  void classify_segments(CandidateSet& out) override {
    host().step("classify_segments", [&] { run_classify("classify_segments", &out, false); });
  }
  TriangleCensus classify_triangles(CandidateSet& out) override {
    return host().step("classify_triangles", [&] { return census_of(run_classify("classify_triangles", &out, true)); });
  }
  TriangleCensus census() override {
    return host().step("census", [&] { return census_of(run_classify(nullptr, nullptr, true)); });
  }
  // The claim passes on the candidates the last classify left in the device pools; only the winners' indices come
  // back (4 bytes each), put in key order here.
  bool select_on_device(const CandidateSet& set, std::vector<uint32_t>& winners) override {
    return host().step("select_on_device", [&] {
      winners.clear();
      const uint32_t n = static_cast<uint32_t>(set.cands.size());
      if (n == 0) return true;
      host().ensure(GDMR_BUF_WINNERS, uint64_t(4) * n, false);
      claims_dirty_ = true;  // the claims stay (the resident loop expects clean ones)
      GpuSubmit s;
      s.passes = {"mis_claim", "mis_check"};
      s.n = n;
      s.clear_mis_claims = true;
      host().submit(s);
      const GpuCounters c = read_counters();
      winners.resize(c.v[GDMR_CNT_MIS_WINNERS]);
      if (!winners.empty()) host().download_bytes(GDMR_BUF_WINNERS, winners.data(), 4 * winners.size());
      ClaimMis::order_winners(set, winners);
      return true;
    });
  }
  void insert(const CandidateSet& set, std::span<const uint32_t> winners) override {
    host().step("insert", [&] { insert_impl(set, winners); });
  }
  uint64_t flip() override { return host().step("flip", [&] { return flip_impl(); }); }
  void fetch(Mesh& out) override {
    host().step("fetch", [&] {
      const auto t0 = std::chrono::steady_clock::now();
      gpu_fetch_mesh(out, nv_, nt_, [&](Mesh& m, uint32_t nv, uint32_t nt) { return fetch_ahead_.take(m, nv, nt); },
                     [&](uint64_t total) -> auto& { return host().staging(total); },
                     [&](const GpuArrayTransfer& a) { host().download_bytes(a.buffer, a.host, a.bytes); },
                     [&](const char* name, std::chrono::steady_clock::time_point t) { host().host_time(name, t); });
      host().host_time("host: fetch (host arrays + download)", t0);
    });
  }
  // The GPU-resident loop (refine/gpu_resident_host.h): batches of whole iterations with their counts on the
  // device; the host reads the state block after each and acts on a halt.
  bool run_resident(uint32_t iterations, uint64_t room, double stop, ResidentBatch& out) override {
    host().step("resident loop", [&] {
      run_resident_batches(host(), iterations, room, stop, growth_, out,
                           [&](const ResidentCapacity& cap, const std::vector<uint32_t>& init, uint32_t n,
                               uint32_t* loop) {
                             const auto t0 = std::chrono::steady_clock::now();
                             host().resident_batch(cap, init, n, loop);
                             device_wait_over();
                             last_batch_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                           });
    });
    return true;
  }
  uint32_t num_triangles() const override { return nt_; }
  uint32_t num_vertices() const override { return nv_; }

  // Host work for the time a resident batch runs on the device (each host calls it between the batch's submit and
  // its wait), readying the fetch (gpu_fetch_ahead.h) where the final size is known (an area bound everywhere) and
  // large enough for the staged fetch: in the first batch of a load, the start of the host arrays' job; the
  // slots, on this thread, in the first batch that follows one of 50 ms or more (so that pinning them is hidden:
  // the first batches of a run take a few ms). In every batch the job may work until the wait is over.
  void while_device_runs() {
    if (!fetch_ahead_tried_) start_fetch_ahead();
    if (slots_pending_ && last_batch_seconds_ >= gpu_fetch_ahead_after_seconds()) {
      slots_pending_ = false;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        host().staging(gpu_mesh_bytes(fetch_ahead_.vertices(), fetch_ahead_.triangles()));
      } catch (const std::exception&) {
        // Not fatal here: the fetch prepares its slots itself, and reports what stops it then.
      }
      host().host_time("host: readying the fetch during a batch (the staging slots)", t0);
    }
    fetch_ahead_.resume();
  }
  // The batch's wait is over: the host may allocate again.
  void device_wait_over() { fetch_ahead_.pause(); }

  void start_fetch_ahead() {
    fetch_ahead_tried_ = true;
    const uint64_t e = growth_.expected_triangles;
    if (!gpu_fetch_ahead_enabled() || e < resident_presize_min_triangles()) return;
    // As the presized device arrays (gpu_resident_host.h reserve_resident): 2% over, the vertices by Euler.
    const uint64_t nt = std::min<uint64_t>(uint64_t(1.02 * double(e)) + 1024, GDMR_MAX_TRIANGLES);
    const uint64_t nv = std::min<uint64_t>(uint64_t(0.51 * double(e)) + nv_ + 1024, GDMR_NONE - 1);
    if (nt <= nt_ || gpu_mesh_bytes(nv, nt) < gpu_staged_transfer_min_bytes()) return;
    fetch_ahead_.start(static_cast<uint32_t>(nv), static_cast<uint32_t>(nt));
    slots_pending_ = true;
  }

  // For the resident loop's host side (refine/gpu_resident_host.h) and gpu_reserve.
  void set_counts(uint32_t nt, uint32_t nv) {
    nt_ = nt;
    nv_ = nv;
  }
  void mark_claims_dirty() { claims_dirty_ = true; }
  void reserve(uint32_t vertices, uint32_t triangles, bool exact = false) { gpu_reserve(host(), vertices, triangles, exact); }
  GpuCounters read_counters() { return host().read_counters_impl(); }
  // The lists trade places: what this pass queued is what the next one reads.
  void swap_work(uint32_t count) {
    host().swap_work_lists();
    work_count_ = count;
  }

  void insert_impl(const CandidateSet& set, std::span<const uint32_t> winners) {
    if (winners.empty()) return;
    std::vector<uint32_t> rec;
    const uint32_t nt = winner_records(set, winners, nv_, nt_, rec);
    const uint32_t w = static_cast<uint32_t>(winners.size());
    reserve(nv_ + w, nt);
    host().ensure(GDMR_BUF_WINNERS, rec.size() * 4, false);
    host().ensure(GDMR_BUF_WORK_OUT, uint64_t(6) * w * 4, false);
    host().upload_bytes(GDMR_BUF_WINNERS, rec.data(), 4 * rec.size());
    GpuSubmit s;
    s.passes = {"insert", "insert_link"};
    s.n = w;
    s.epoch = ++epoch_;
    s.work_capacity = work_capacity();
    host().submit(s);
    nv_ += w;
    nt_ = nt;
    const GpuCounters c = read_counters();
    c.check_work_list("insert");
    swap_work(c.v[GDMR_CNT_WORK_OUT]);
  }

  // Flip rounds until no queued edge is flippable.
  uint64_t flip_impl() {
    uint64_t flips = 0;
    while (work_count_ > 0) {
      host().ensure(GDMR_BUF_WORK_OUT, uint64_t(4) * work_count_ * 4, false);
      host().ensure(GDMR_BUF_WORK_FLAG, uint64_t(work_count_) * 4, false);
      GpuSubmit s;
      s.passes = {"flip_mark", "flip_apply", "flip_link"};
      s.n = work_count_;
      s.epoch = ++epoch_;
      s.work_capacity = work_capacity();
      host().submit(s);
      const GpuCounters c = read_counters();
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

 protected:
  // The passes of one resident iteration (resident_iteration_steps(), refine/gpu_resident_host.h), each with the
  // parameters it reads: `launch(step, params)` records or queues it.
  template <class Launch>
  void resident_launches(Params p, Launch&& launch) {
    p.flags |= GDMR_PF_RESIDENT;
    p.work_capacity = static_cast<uint32_t>(
        std::min(host().buffer_bytes(GDMR_BUF_WORK_IN), host().buffer_bytes(GDMR_BUF_WORK_OUT)) / 4);
    for (const ResidentStep& s : resident_iteration_steps()) {
      if (s.new_epoch) p.epoch = ++epoch_;
      Params q = p;
      if (s.kind == ResidentStep::Kind::kPlan) q.n = s.plan;
      if (s.kind == ResidentStep::Kind::kPass) {
        q.base = s.slot;
        if (s.round % 2 == 1) q.flags |= GDMR_PF_SWAP_WORK;
      }
      launch(s, q);
    }
  }

  Params params_;  // the rules' numbers and flags, the same for every pass of a run
  uint32_t nv_ = 0, nt_ = 0, epoch_ = 0, work_count_ = 0;
  bool claims_dirty_ = false;  // mis_claim / win_at hold marks the resident loop must clear first
  ResidentGrowth growth_;      // how fast the mesh grew in the resident loop's last batch
  GpuFetchAhead fetch_ahead_;  // the fetch's host arrays, readied during the resident loop
  bool fetch_ahead_tried_ = false;  // this load's readying was started (or found useless)
  bool slots_pending_ = false;      // the readying still has the slots to pin on this thread
  double last_batch_seconds_ = 0;   // the wall time of the latest resident batch (its submit to its wait's end)

 private:
  Host& host() { return static_cast<Host&>(*this); }

  void load_impl(Mesh& mesh, const RefineOptions& opt) {
    check_gpu_coordinate_range(mesh, host().api_name());
    nv_ = mesh.num_vertices();
    nt_ = mesh.num_triangles();
    const uint32_t ns = static_cast<uint32_t>(mesh.segments.size());
    host().create_buffers(mesh, opt);
    gpu_upload_mesh(mesh, [&](uint64_t total) -> auto& { return host().staging(total); },
                    [&](const GpuArrayTransfer& a) { host().upload_bytes(a.buffer, a.host, a.bytes); });
    if (ns) {
      host().upload_bytes(GDMR_BUF_SEGMENTS, mesh.segments.data(), sizeof(Segment) * ns);
      const std::vector<uint32_t> flags = small_angle_flags(mesh, opt.shell_angle_deg);
      host().upload_bytes(GDMR_BUF_SEG_FLAGS, flags.data(), 4 * flags.size());
    }
    if (!mesh.regions.empty()) {
      const std::vector<Vec2> regions = gpu_region_table(mesh);
      host().upload_bytes(GDMR_BUF_REGIONS, regions.data(), sizeof(Vec2) * regions.size());
    }
    if (opt.sizing) host().upload_bytes(GDMR_BUF_SIZING, opt.sizing->data().data(), 8 * opt.sizing->data().size());
    work_count_ = 0;
    epoch_ = 0;
    claims_dirty_ = Host::kClaimsStartDirty;
    growth_ = ResidentGrowth{};
    fetch_ahead_.drop();
    fetch_ahead_tried_ = slots_pending_ = false;
    last_batch_seconds_ = 0;
    if (const SizeEstimate e = estimate_refined_size(mesh, opt); e.area_bounded) growth_.expected_triangles = e.triangles;
    params_ = Params{};
    set_rule_params(params_, opt);
    params_.num_segments = ns;
  }

  // A classify pass (null: the census alone), re-run after growing the candidate pools when they overflowed; the
  // candidates and their footprints are downloaded into `out`. With `with_census`, the census pass runs first in
  // the same submit.
  GpuCounters run_classify(const char* pass, CandidateSet* out, bool with_census) {
    for (;;) {
      GpuSubmit s;
      s.passes = {with_census ? "census" : pass, with_census ? pass : nullptr};
      s.n = nt_;
      s.epoch = ++epoch_;
      host().submit(s);
      const GpuCounters c = read_counters();
      if (c.pools_overflowed()) {
        host().ensure(GDMR_BUF_CANDS, uint64_t(56) * c.v[GDMR_CNT_CANDS] + 56, false);
        host().ensure(GDMR_BUF_FOOTPRINT, uint64_t(4) * c.v[GDMR_CNT_FOOTPRINT] + 4, false);
        continue;
      }
      if (out)
        append_candidates(*out, c, [&](std::span<Candidate> cands, std::span<uint32_t> fp) {
          host().download_bytes(GDMR_BUF_CANDS, cands.data(), cands.size_bytes());
          host().download_bytes(GDMR_BUF_FOOTPRINT, fp.data(), fp.size_bytes());
        });
      return c;
    }
  }

  TriangleCensus census_of(const GpuCounters& c) const { return census_from_counters(c, nt_); }
  uint32_t work_capacity() { return static_cast<uint32_t>(host().buffer_bytes(GDMR_BUF_WORK_OUT) / 4); }
};

}  // namespace gdmr
