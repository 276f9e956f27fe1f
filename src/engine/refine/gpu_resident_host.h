// The GPU-resident loop, host side, shared by the Vulkan and CUDA hosts: the state block, the plan of an
// iteration, capacities per batch and the batch loop (part of refine/gpu_host.h, which includes it).
#pragma once
#include "gpu_host.h"

namespace gdmr {

// ---- The GPU-resident loop, host side (shared by the Vulkan and CUDA hosts) ----

// What the host guarantees the device for one batch (layout.h GDMR_LOOP_CAP_*).
struct ResidentCapacity {
  uint64_t triangles = 0, vertices = 0, work = 0, winners = 0;
};

// The state block a batch starts from: no slot, no halt, the counts, the Steiner room and stop, the capacities.
inline std::vector<uint32_t> resident_loop_block(uint32_t nt, uint32_t nv, uint64_t steiner_room, double mean_quality_stop,
                                                 const ResidentCapacity& cap) {
  auto clamp32 = [](uint64_t v) { return static_cast<uint32_t>(std::min<uint64_t>(v, GDMR_NONE - 1)); };
  std::vector<uint32_t> w(GDMR_LOOP_STATS, 0);
  w[GDMR_LOOP_NT] = nt;
  w[GDMR_LOOP_NV] = nv;
  w[GDMR_LOOP_ROOM] = steiner_room >= GDMR_NONE ? GDMR_NONE : static_cast<uint32_t>(steiner_room);
  const double stop = mean_quality_stop > 0 ? mean_quality_stop : 0.0;
  uint64_t bits;
  std::memcpy(&bits, &stop, 8);
  w[GDMR_LOOP_STOP_LO] = static_cast<uint32_t>(bits);
  w[GDMR_LOOP_STOP_HI] = static_cast<uint32_t>(bits >> 32);
  w[GDMR_LOOP_CAP_TRIS] = clamp32(cap.triangles);
  w[GDMR_LOOP_CAP_VERTS] = clamp32(cap.vertices);
  w[GDMR_LOOP_CAP_WORK] = clamp32(cap.work);
  w[GDMR_LOOP_CAP_WINNERS] = clamp32(cap.winners);
  return w;
}

// Stats record `k` of a state block read back after a submit.
inline DeviceIteration resident_iteration(const uint32_t* loop, uint32_t k) {
  const uint32_t* r = loop + GDMR_LOOP_STATS + GDMR_STAT_WORDS * k;
  DeviceIteration it;
  it.segment_phase = r[GDMR_STAT_SEGMENT_PHASE] != 0;
  it.candidates = r[GDMR_STAT_CANDIDATES];
  it.winners = r[GDMR_STAT_WINNERS];
  it.flips = r[GDMR_STAT_FLIPS];
  it.triangles = r[GDMR_STAT_TRIANGLES];
  it.flip_rounds = r[GDMR_STAT_ROUNDS];
  GpuCounters c{};
  c.v[GDMR_CNT_POOR] = r[GDMR_STAT_POOR];
  c.v[GDMR_CNT_POOR_AREA] = r[GDMR_STAT_POOR_AREA];
  c.v[GDMR_CNT_EXEMPT] = r[GDMR_STAT_EXEMPT];
  c.v[GDMR_CNT_REJECTED] = r[GDMR_STAT_REJECTED];
  c.v[GDMR_CNT_WORST_RATIO] = r[GDMR_STAT_WORST_RATIO];
  c.v[GDMR_CNT_QSUM_LO] = r[GDMR_STAT_QSUM_LO];
  c.v[GDMR_CNT_QSUM_HI] = r[GDMR_STAT_QSUM_HI];
  it.census = census_from_counters(c, loop[GDMR_LOOP_NT]);
  return it;
}

// The plan of one resident iteration, as a list of steps both hosts record in order: a loop_plan step, a pass over
// a dispatch slot, or scan_tiles (one workgroup). `round` numbers the flip rounds from 1 (odd rounds read the work
// lists crossed: GDMR_PF_SWAP_WORK).
struct ResidentStep {
  enum class Kind { kPlan, kPass, kScanTiles } kind;
  uint32_t plan = 0;  // GDMR_PLAN_* for kPlan
  const char* pass = nullptr;  // the pass's shader / kernel name for kPass
  uint32_t slot = 0;
  uint32_t round = 0;
  bool new_epoch = false;  // the pass starts a new epoch (as the host-driven passes' submits do)
};
inline const std::vector<ResidentStep>& resident_iteration_steps() {
  static const std::vector<ResidentStep> steps = [] {
    using K = ResidentStep::Kind;
    std::vector<ResidentStep> s;
    auto plan = [&](uint32_t p) { s.push_back({K::kPlan, p, nullptr, 0, 0, false}); };
    auto pass = [&](const char* name, uint32_t slot, bool epoch, uint32_t round = 0) {
      s.push_back({K::kPass, 0, name, slot, round, epoch});
    };
    plan(GDMR_PLAN_BEGIN);
    pass("classify_segments", GDMR_SLOT_TRIS, true);
    plan(GDMR_PLAN_SEGMENTS);
    pass("census", GDMR_SLOT_CLASSIFY, true);
    pass("classify_triangles", GDMR_SLOT_CLASSIFY, false);
    plan(GDMR_PLAN_TRIANGLES);
    pass("mis_claim", GDMR_SLOT_CANDS, false);
    pass("mis_check", GDMR_SLOT_CANDS, false);
    pass("scan_reduce", GDMR_SLOT_SCAN, false);
    s.push_back({K::kScanTiles, 0, "scan_tiles", 0, 0, false});
    pass("scan_emit", GDMR_SLOT_SCAN, false);
    plan(GDMR_PLAN_EMITTED);
    pass("insert", GDMR_SLOT_WINNERS, true);
    pass("insert_link", GDMR_SLOT_WINNERS, false);
    plan(GDMR_PLAN_INSERTED);
    for (uint32_t r = 1; r <= kResidentFlipRounds; ++r) {
      pass("flip_mark", GDMR_SLOT_WORK, true, r);
      pass("flip_apply", GDMR_SLOT_WORK, false, r);
      pass("flip_link", GDMR_SLOT_WORK, false, r);
      plan(GDMR_PLAN_FLIPPED);
    }
    plan(GDMR_PLAN_END);
    return s;
  }();
  return steps;
}

// The host side of a resident batch for either GPU host `B`, which provides: buffer_bytes(b), ensure(b, bytes),
// reserve(vertices, triangles), read_counters(), swap_work(count), flip_impl(), set_counts(nt, nv),
// mark_claims_dirty(), num_triangles(), num_vertices(), and max_dispatch_items(): the most invocations one dispatch
// may have (Vulkan: maxComputeWorkGroupCount x 128; CUDA's grid-stride kernels: no limit).

// The most triangles a resident batch may reach on such a device: its flip rounds dispatch up to 2 per triangle.
inline uint64_t resident_triangle_limit(uint64_t max_dispatch_items) {
  return std::min<uint64_t>(GDMR_MAX_TRIANGLES, max_dispatch_items / 2 - 64);
}
[[noreturn]] inline void resident_too_large(uint64_t triangles, uint64_t limit) {
  throw LimitError("the GPU-resident loop would need " + std::to_string(triangles) + " triangles, more than the " +
                   std::to_string(limit) + " this device's dispatch limit allows it (--loop passes goes further)");
}

// Capacities for a batch of `iterations`. Every growth halt costs a submit, the batch's remaining (empty) dispatches
// and a reallocation, so the host reserves for the growth it expects: the per-iteration growth factor of the
// batches so far (ResidentGrowth), over the whole batch, at most 16x. The device halts for more when that is not
// enough. Work lists are long enough for any flip round (a round queues at most 4 edges per flip, and a flip takes
// two triangles).
struct ResidentGrowth {
  double per_iteration = 1.5;  // triangles after / before one iteration, from the last batch (a guess before it)
  // Candidates the latest iteration classified (the pools are sized from it; UINT64_MAX before the first batch) and
  // the most footprint entries per candidate seen (the footprint pool follows it).
  uint64_t candidates = UINT64_MAX, winners = UINT64_MAX;
  double footprint_per_candidate = 8;
  // The refined mesh's size where the bounds tell it up front (refine/size_estimate.h: an area bound on every
  // initial triangle), 0 where they do not or where reserving it failed: the first reserve sizes the arrays for it.
  uint64_t expected_triangles = 0;
  // The arrays were reserved for expected_triangles (once: reserving again would add the vertices made since).
  bool presized = false;
  // After a halt that asked for pools of `cands` candidates or records of `wins` winners: never sized below that.
  void demand(uint64_t cands, uint64_t wins) {
    if (candidates != UINT64_MAX) candidates = std::max(candidates, cands);
    if (winners != UINT64_MAX) winners = std::max(winners, wins);
  }
  // After a submit that completed `done` iterations taking the mesh from `before` to `after` triangles.
  void observe(uint64_t before, uint64_t after, uint32_t done) {
    if (done > 0 && before > 0 && after >= before) per_iteration = std::pow(double(after) / double(before), 1.0 / done);
  }
  double headroom(uint32_t iterations) const { return std::clamp(std::pow(per_iteration, double(iterations)), 1.0, 16.0); }
};
// Area-bounded runs expected to reach this many triangles (2^21; GDMR_PRESIZE_MIN_TRIANGLES sets it, for the
// tests) get their arrays at the expected size at once.
inline uint64_t resident_presize_min_triangles() {
  const char* e = std::getenv("GDMR_PRESIZE_MIN_TRIANGLES");
  return e && *e ? std::strtoull(e, nullptr, 10) : uint64_t(1) << 21;
}

template <class B>
ResidentCapacity reserve_resident(B& b, uint32_t iterations, ResidentGrowth& growth) {
  const uint64_t nt = b.num_triangles(), nv = b.num_vertices();
  const uint64_t limit = resident_triangle_limit(b.max_dispatch_items());
  if (nt > limit) resident_too_large(nt, limit);
  // The growth expected, but at most 10% or 2M triangles beyond the mesh, and to exactly that size: the growth
  // of area-bounded refinement slows over its last batches while the last batch's rate says it will not, and the
  // peak device memory of a run is its last reservation (H100, Lake Superior 110M: with 2x headroom CUDA held
  // 760 B/triangle, 79 GB). A batch that needs more halts for it and grows by what its next iteration needs.
  const double f = std::min(growth.headroom(iterations), 1.0 + std::max(0.1, double(2u << 20) / std::max<uint64_t>(nt, 1)));
  // Where the final size is known (an area bound everywhere), the arrays are reserved for it (2% over, the
  // vertices by Euler's V ~ T/2) before the first batch: one allocation per array instead of a dozen growth steps,
  // each a new block and a copy (Vulkan on an H100 spent 3.5 of its 6 s at 109M triangles in them, run 6) and the
  // old block held beside the new one (the peak). The estimate stays good to a few percent on such runs; when it is
  // short the device halts for more as before, and when the memory is not there it is dropped.
  auto reserve_for = [&](double vertices, double triangles) {  // exactly, 1024 over, within the limits
    b.reserve(static_cast<uint32_t>(std::min<double>(vertices + 1024, GDMR_NONE - 1)),
              static_cast<uint32_t>(std::min<double>(triangles + 1024, double(limit))), true);
  };
  // Once presized, the arrays get no headroom until the mesh passes the estimate (a batch that needs more before
  // that halts for exactly what it needs): headroom near the end, 10% over a mesh already close to its final size,
  // was a last growth step that copied every array and held old and new blocks together (H200 run 13, 109M: the
  // triangle arrays grew from 112.8M to 118M triangles two batches before the end), and reserving again each
  // batch added the vertices made since to the vertex arrays, which ended at twice the vertices the mesh has.
  if (!growth.presized && growth.expected_triangles >= resident_presize_min_triangles() && growth.expected_triangles > nt) {
    const double e = double(growth.expected_triangles);
    try {
      reserve_for(std::max<double>(nv * f, 0.51 * e + nv), std::max<double>(nt * f, 1.02 * e));
      growth.presized = true;
    } catch (const LimitError&) {
      growth.expected_triangles = 0;  // grow as the mesh does
    }
  }
  if (!growth.presized || nt >= growth.expected_triangles) try {
      reserve_for(nv * f, nt * f);
    } catch (const LimitError&) {
      // Headroom is an optimisation: under a memory budget (--gpu-memory) or a full device, go on with what fits;
      // the device halts for what an iteration really needs, and only that ends the run at the limit.
    }
  ResidentCapacity cap;
  cap.triangles = cap.vertices = UINT64_MAX;
  for (uint32_t k = 0; k < GDMR_NUM_BUFFERS; ++k) {
    const uint64_t n = b.buffer_bytes(k) / kGpuBuffers[k].bytes;
    if (kGpuBuffers[k].per == GpuPer::kTriangle) cap.triangles = std::min(cap.triangles, n);
    if (kGpuBuffers[k].per == GpuPer::kVertex) cap.vertices = std::min(cap.vertices, n);
  }
  cap.triangles = std::min(cap.triangles, limit);
  try {
    for (uint32_t k : {GDMR_BUF_WORK_IN, GDMR_BUF_WORK_OUT, GDMR_BUF_WORK_FLAG}) b.ensure(k, 4 * (2 * cap.triangles + 64), true);
  } catch (const LimitError&) {
    // The batch may then reach only as many triangles as the work lists serve (a growth halt asks for more).
    const uint64_t work = std::min({b.buffer_bytes(GDMR_BUF_WORK_IN), b.buffer_bytes(GDMR_BUF_WORK_OUT),
                                    b.buffer_bytes(GDMR_BUF_WORK_FLAG)}) / 4;
    cap.triangles = std::min(cap.triangles, work > 128 ? (work - 64) / 2 : 0);
  }
  b.ensure(GDMR_BUF_SCAN, 8 * gpu_scan_tiles(cap.triangles));
  // Candidate pools and winner records for what the batch is expected to classify: the latest iteration's
  // candidates and winners (or more, where a halt asked for more) grown as the mesh is expected to grow (f), with a
  // quarter more, at most one per triangle; before the first batch, a third of the triangles the batch is expected
  // to reach (not of the arrays' capacity: presized arrays hold the whole run's mesh, and pools for a third of it
  // would sit beside them, to be shrunk after one batch). Pools far larger are shrunk (scratch: nothing is
  // copied): the poor triangles fall to a few percent of the mesh over the last batches, and a pool sized for the
  // busiest iteration would be most of the peak. A classify or a set that needs more halts the batch, which runs
  // again after they grow.
  auto expect = [&](uint64_t last) {
    if (last == UINT64_MAX) return std::min<uint64_t>(cap.triangles, static_cast<uint64_t>(double(nt) * f)) / 3 + 1;
    return std::max(last, std::min<uint64_t>(cap.triangles, static_cast<uint64_t>(1.25 * double(last) * f) + 4096));
  };
  const uint64_t pool = expect(growth.candidates), wins = std::min(pool, expect(growth.winners));
  const uint64_t fp = static_cast<uint64_t>(double(pool) * growth.footprint_per_candidate);
  // (Keeping the pools at their largest when the arrays are presized saved Vulkan 0.6 s of 3.9 at 109M triangles
  // on an H100 but raised the peak to 196-201 B/triangle, past the 200 of issue 17: run 8, docs/BENCHMARKS.md.)
  if (growth.candidates != UINT64_MAX) {  // before an iteration has completed, pools are only what halts grew
    b.shrink_scratch(GDMR_BUF_CANDS, 56 * pool);
    b.shrink_scratch(GDMR_BUF_FOOTPRINT, 4 * fp);
    b.shrink_scratch(GDMR_BUF_WINNERS, 16 * wins);
  }
  try {
    b.ensure(GDMR_BUF_CANDS, 56 * pool, true);
    b.ensure(GDMR_BUF_FOOTPRINT, 4 * fp, true);
    b.ensure(GDMR_BUF_WINNERS, 16 * wins, true);
  } catch (const LimitError&) {
    // As above: the pools then grow when a classify or a set overflows them.
  }
  cap.work = std::min({b.buffer_bytes(GDMR_BUF_WORK_IN), b.buffer_bytes(GDMR_BUF_WORK_OUT), b.buffer_bytes(GDMR_BUF_WORK_FLAG)}) / 4;
  cap.winners = b.buffer_bytes(GDMR_BUF_WINNERS) / 16;
  return cap;
}

// Reads a batch's state block (read back after the submit): appends its completed iterations to `out` and acts on
// its halt. Returns true when the batch is over (all iterations done, or a stop the driver must see); false when
// the host must submit again (`iterations` and `room` then count what is left).
template <class B>
bool resident_outcome(B& b, const uint32_t* loop, uint32_t& iterations, uint64_t& room, ResidentGrowth& growth,
                      ResidentBatch& out) {
  const uint32_t done = loop[GDMR_LOOP_DONE];
  for (uint32_t k = 0; k < done; ++k) {
    out.iterations.push_back(resident_iteration(loop, k));
    if (room != UINT64_MAX) room -= std::min<uint64_t>(room, out.iterations.back().winners);
  }
  iterations -= done;
  b.set_counts(loop[GDMR_LOOP_NT], loop[GDMR_LOOP_NV]);
  switch (loop[GDMR_LOOP_HALT]) {
    case GDMR_HALT_NONE: return iterations == 0;
    case GDMR_HALT_CONVERGED:
    case GDMR_HALT_MEAN_QUALITY:
      out.halt = loop[GDMR_LOOP_HALT] == GDMR_HALT_CONVERGED ? ResidentBatch::Halt::kConverged
                                                             : ResidentBatch::Halt::kMeanQuality;
      out.last_census = resident_iteration(loop, done).census;
      return true;
    case GDMR_HALT_STEINER: out.halt = ResidentBatch::Halt::kSteinerCap; return true;
    case GDMR_HALT_GROW: {
      b.mark_claims_dirty();  // the halt may have come after the claims
      const GpuCounters c = b.read_counters();
      if (c.pools_overflowed()) {
        // Twice what this classify wanted (the next iterations want more), or just that where twice cannot be
        // had: NVIDIA's Vulkan allows no single allocation over 4 GiB, which twice the candidates of a 67M-triangle
        // mesh passed (H100 run 5, docs/BENCHMARKS.md), and a --gpu-memory budget may allow the one and not the other.
        auto grow_pool = [&](uint32_t buffer, uint64_t bytes_each, uint64_t wanted) {
          try {
            b.ensure(buffer, bytes_each * (2 * wanted + 1));
          } catch (const LimitError&) {
            b.ensure(buffer, bytes_each * (wanted + 1), true);  // exact: no 1.5x growth step either
          }
        };
        grow_pool(GDMR_BUF_CANDS, 56, c.v[GDMR_CNT_CANDS]);
        grow_pool(GDMR_BUF_FOOTPRINT, 4, c.v[GDMR_CNT_FOOTPRINT]);
        growth.demand(c.v[GDMR_CNT_CANDS], 0);
        if (c.v[GDMR_CNT_CANDS] > 0)
          growth.footprint_per_candidate = std::max(growth.footprint_per_candidate, double(c.v[GDMR_CNT_FOOTPRINT]) / c.v[GDMR_CNT_CANDS]);
      }
      if (loop[GDMR_LOOP_NEED_TRIS] > GDMR_MAX_TRIANGLES)
        throw LimitError("mesh would exceed the 2^30 triangles an edge reference can address");
      const uint64_t limit = resident_triangle_limit(b.max_dispatch_items());
      if (loop[GDMR_LOOP_NEED_TRIS] > limit) resident_too_large(loop[GDMR_LOOP_NEED_TRIS], limit);
      // With room for the iteration after as well (meshes grow by a similar factor each iteration).
      auto ahead = [](uint64_t need, uint64_t now, uint64_t limit) {
        need = std::max(need, now);
        return static_cast<uint32_t>(std::min<uint64_t>(need + (need - std::min(need, now)) + 1024, limit));
      };
      try {
        b.reserve(ahead(loop[GDMR_LOOP_NEED_VERTS], loop[GDMR_LOOP_NV], GDMR_NONE - 1),
                  ahead(loop[GDMR_LOOP_NEED_TRIS], loop[GDMR_LOOP_NT], GDMR_MAX_TRIANGLES), true);
      } catch (const LimitError&) {  // no room ahead: what this iteration needs, or the limit ends the run
        b.reserve(std::max(loop[GDMR_LOOP_NEED_VERTS], loop[GDMR_LOOP_NV]), std::max(loop[GDMR_LOOP_NEED_TRIS], loop[GDMR_LOOP_NT]), true);
      }
      // Work lists for the triangles asked for (else the batch's capacity would not rise and it would halt again).
      for (uint32_t k : {GDMR_BUF_WORK_IN, GDMR_BUF_WORK_OUT, GDMR_BUF_WORK_FLAG})
        b.ensure(k, 4 * (2 * uint64_t(std::max(loop[GDMR_LOOP_NEED_TRIS], loop[GDMR_LOOP_NT])) + 64), true);
      const uint64_t need_w = loop[GDMR_LOOP_NEED_WINNERS];
      growth.demand(0, need_w);
      b.ensure(GDMR_BUF_WINNERS, 16 * 2 * need_w);
      for (uint32_t k : {GDMR_BUF_WORK_IN, GDMR_BUF_WORK_OUT, GDMR_BUF_WORK_FLAG}) b.ensure(k, 4 * 6 * need_w);
      return false;
    }
    case GDMR_HALT_FLIPS:
      // The last iteration's recorded flip rounds ran out (an even number of them: its work list is in WORK_OUT).
      b.swap_work(loop[GDMR_LOOP_PENDING_WORK]);
      out.iterations.back().flips += b.flip_impl();
      if (loop[GDMR_LOOP_CAPPED]) {
        out.halt = ResidentBatch::Halt::kSteinerCap;
        return true;
      }
      return iterations == 0;
  }
  throw std::logic_error("resident loop: a flip work list overflowed its capacity (halt " +
                         std::to_string(loop[GDMR_LOOP_HALT]) + ")");
}

// The resident loop's batches, for either GPU host: reserve, then `submit(cap, init, iterations, loop)` records or
// queues `iterations` iterations starting from the state block `init` and copies the block back into `loop`; the
// outcome is read and acted on, and the host submits again until the iterations are done or a stop comes.
template <class B, class Submit>
void run_resident_batches(B& b, uint32_t iterations, uint64_t room, double stop, ResidentGrowth& growth,
                          ResidentBatch& out, Submit&& submit) {
  iterations = std::min(iterations, kMaxResidentBatch);
  std::vector<uint32_t> loop(GDMR_LOOP_WORDS(kMaxResidentBatch));
  uint32_t stalled = 0;  // submits in a row that completed no iteration
  while (iterations > 0) {
    const ResidentCapacity cap = reserve_resident(b, iterations, growth);
    submit(cap, resident_loop_block(b.num_triangles(), b.num_vertices(), room, stop, cap), iterations, loop.data());
    ++out.submits;
    const uint64_t before = b.num_triangles();
    const size_t done_before = out.iterations.size();
    const bool over = resident_outcome(b, loop.data(), iterations, room, growth, out);
    growth.observe(before, b.num_triangles(), static_cast<uint32_t>(out.iterations.size() - done_before));
    if (out.iterations.size() > done_before) {
      growth.candidates = out.iterations.back().candidates;
      growth.winners = out.iterations.back().winners;
      stalled = 0;
    } else if (++stalled > 16) {  // every halt grows what it asked for: a loop of halts is a bug, not a hang
      throw std::logic_error("resident loop: 16 submits in a row completed no iteration (halt " +
                             std::to_string(loop[GDMR_LOOP_HALT]) + ")");
    }
    if (over) return;
  }
}

}  // namespace gdmr
