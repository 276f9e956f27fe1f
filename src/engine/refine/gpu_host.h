// Host-side pieces every GPU backend shares, so the Vulkan and CUDA hosts cannot drift apart: the counter block
// the passes fill (layout.h GDMR_CNT_*), the census read from it, the winner records with slots allocated in the
// serial reference's order, appending downloaded candidates to a CandidateSet, the buffer table's element sizes and
// initial counts, and the pass scalars derived from the options.
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>
#ifdef __linux__
#include <sys/mman.h>
#endif

#include "core/error.h"
#include "core/layout.h"
#include "refine/backend.h"
#include "refine/candidates.h"
#include "core/refine_options.h"
#include "refine/rule_params.h"
#include "refine/sizing_field.h"

namespace gdmr {

// Bytes per element of each table buffer (GDMR_BUF_* order), and what its element count follows.
enum class GpuPer { kVertex, kTriangle, kSegment, kRegion, kCandidate, kFixed, kSizing };
struct GpuBufferSpec {
  const char* name;
  uint64_t bytes;
  GpuPer per;
};
inline constexpr GpuBufferSpec kGpuBuffers[GDMR_NUM_BUFFERS] = {
    {"points", 16, GpuPer::kVertex},        {"vert_kind", 4, GpuPer::kVertex},   {"tri_v", 12, GpuPer::kTriangle},
    {"tri_n", 12, GpuPer::kTriangle},       {"tri_seg", 12, GpuPer::kTriangle},  {"tri_region", 4, GpuPer::kTriangle},
    {"segments", 12, GpuPer::kSegment},     {"seg_flags", 4, GpuPer::kSegment},  {"regions", 16, GpuPer::kRegion},
    {"candidates", 56, GpuPer::kCandidate}, {"footprint", 4, GpuPer::kFixed},    {"counters", 4, GpuPer::kFixed},
    {"edge_claim", 16, GpuPer::kTriangle},  {"tri_mark", 4, GpuPer::kTriangle},  {"forward", 16, GpuPer::kTriangle},
    {"flip_claim", 8, GpuPer::kTriangle},   {"winners", 16, GpuPer::kFixed},     {"work_in", 4, GpuPer::kFixed},
    {"work_out", 4, GpuPer::kFixed},        {"work_flag", 4, GpuPer::kFixed},    {"sizing", 8, GpuPer::kSizing},
    {"mis_claim", 8, GpuPer::kTriangle},    {"win_at", 4, GpuPer::kTriangle},    {"scan", 8, GpuPer::kFixed},
    {"loop", 4, GpuPer::kFixed},
};

// The resident loop's largest batch (RefineOptions::resident_batch is clamped to it): its state block has a stats
// record per iteration.
inline constexpr uint32_t kMaxResidentBatch = 64;
// Flip rounds recorded per resident iteration (even: the work list then ends in the buffer the host reads next).
// Iterations that need more halt the batch with GDMR_HALT_FLIPS and the host finishes their flips.
inline constexpr uint32_t kResidentFlipRounds = 10;
static_assert(kResidentFlipRounds % 2 == 0);
// Scan tiles (scan_reduce / scan_emit groups, two uints each in the scan buffer) covering `triangles`.
inline uint64_t gpu_scan_tiles(uint64_t triangles) { return triangles / GDMR_SCAN_TILE + 1; }

// Elements buffer b starts with for `mesh` (twice the mesh's size for per-vertex and per-triangle arrays, so the
// first iterations need no growth).
inline uint64_t gpu_initial_count(uint32_t b, const Mesh& mesh, const RefineOptions& opt) {
  const uint64_t vcap = std::max<uint64_t>(uint64_t(mesh.num_vertices()) * 2, 1024);
  const uint64_t tcap = std::max<uint64_t>(uint64_t(mesh.num_triangles()) * 2, 1024);
  switch (kGpuBuffers[b].per) {
    case GpuPer::kVertex: return vcap;
    case GpuPer::kTriangle: return tcap;
    case GpuPer::kSegment: return std::max<uint64_t>(mesh.segments.size(), 1);
    case GpuPer::kRegion: return std::max<uint64_t>(mesh.regions.size(), 1);
    case GpuPer::kCandidate: return tcap;
    case GpuPer::kSizing: return opt.sizing ? opt.sizing->data().size() : 1;
    case GpuPer::kFixed: break;
  }
  switch (b) {
    case GDMR_BUF_COUNTERS: return GDMR_NUM_COUNTERS;
    case GDMR_BUF_FOOTPRINT: return tcap * 8;
    case GDMR_BUF_WINNERS: return tcap / 2;
    case GDMR_BUF_SCAN: return gpu_scan_tiles(tcap);
    case GDMR_BUF_LOOP: return GDMR_LOOP_WORDS(kMaxResidentBatch);
  }
  return tcap * 2;
}

// The region table as the GPU reads it: (attribute, max area) per region.
inline std::vector<Vec2> gpu_region_table(const Mesh& mesh) {
  std::vector<Vec2> regions(mesh.regions.size());
  for (size_t r = 0; r < regions.size(); ++r) regions[r] = {mesh.regions[r].attribute, mesh.regions[r].max_area};
  return regions;
}

// The GPU predicates' exact stage (expansion arithmetic in doubles) is exact for coordinates that are 0 or of
// magnitude 2^-200 .. 2^200 (shaders/predicates.glsl documents why): beyond that a product could underflow or
// overflow and a sign come out wrong. The GPU backends refuse such a mesh at load, naming the vertex, rather than
// risk it; the serial reference (exact arithmetic with CGAL) takes any finite coordinates.
inline void check_gpu_coordinate_range(const Mesh& mesh, const std::string& backend) {
  const double lo = std::ldexp(1.0, -200), hi = std::ldexp(1.0, 200);
  for (size_t i = 0; i < mesh.points.size(); ++i)
    for (double x : {mesh.points[i].x, mesh.points[i].y}) {
      const double a = std::fabs(x);
      if (a != 0 && (a < lo || a >= hi)) {
        char num[32];
        std::snprintf(num, sizeof num, "%.17g", x);
        throw std::runtime_error(backend + " backend: vertex " + std::to_string(i) + " has the coordinate " + num +
                                 ", outside the GPU predicates' exact range (0 or 2^-200 <= |x| < 2^200); "
                                 "use --backend cpu for this input");
      }
    }
}

// The GDMR_PF_* flags of every pass.
inline uint32_t gpu_pass_flags(const RefineOptions& opt) {
  return (opt.concentric_shells ? GDMR_PF_SHELLS : 0u) | (opt.regional_areas ? GDMR_PF_REGIONAL : 0u) |
         (opt.no_boundary_steiner == 1 ? GDMR_PF_NO_BOUNDARY : 0u) |
         (opt.no_boundary_steiner >= 2 ? GDMR_PF_NO_SEGMENT : 0u) | (opt.sizing ? GDMR_PF_SIZING : 0u);
}

// The rules' numbers (refine/rule_params.h, formed exactly as the serial reference forms them), the global area
// bound and the pass flags, into either host's pass-parameter block.
template <class Params>
void set_rule_params(Params& p, const RefineOptions& opt) {
  const RuleParams r = rule_params(opt);
  p.ratio_bound2 = r.ratio_bound2;
  p.off_constant = r.off_constant;
  p.lens = r.lens;
  p.max_area = opt.max_area;
  p.flags = gpu_pass_flags(opt);
}

// The COUNTERS buffer as the passes leave it.
struct GpuCounters {
  uint32_t v[GDMR_NUM_COUNTERS];
  uint64_t qsum() const { return uint64_t(v[GDMR_CNT_QSUM_LO]) | (uint64_t(v[GDMR_CNT_QSUM_HI]) << 32); }
  bool pools_overflowed() const { return v[GDMR_CNT_OVERFLOW] & 1u; }
  // The flip work lists are sized from counts the host knows, so an overflow there is a bug, never input.
  void check_work_list(const char* pass) const {
    if (v[GDMR_CNT_OVERFLOW] & 4u) throw std::logic_error(std::string(pass) + ": flip work list overflowed its capacity");
  }
};

inline TriangleCensus census_from_counters(const GpuCounters& c, uint32_t num_triangles) {
  TriangleCensus cs;
  cs.triangles = num_triangles;
  cs.poor = c.v[GDMR_CNT_POOR];
  cs.poor_area = c.v[GDMR_CNT_POOR_AREA];
  cs.exempt = c.v[GDMR_CNT_EXEMPT];
  cs.rejected = c.v[GDMR_CNT_REJECTED];
  float worst;
  std::memcpy(&worst, &c.v[GDMR_CNT_WORST_RATIO], 4);
  cs.worst_ratio = worst;
  cs.mean_quality = num_triangles ? double(c.qsum()) / GDMR_QUALITY_SCALE / num_triangles : 0;
  return cs;
}

// Winner records for the insert passes (4 uints each: candidate, new vertex, first new triangle, unused). Slots
// follow the serial reference's order — vertex nv + k, triangles appended winner by winner — so every backend
// builds identical arrays. Returns the triangle count after the insertion.
inline uint32_t winner_records(const CandidateSet& set, std::span<const uint32_t> winners, uint32_t nv, uint32_t nt,
                               std::vector<uint32_t>& rec) {
  rec.assign(4 * winners.size(), 0);
  for (size_t k = 0; k < winners.size(); ++k) {
    rec[4 * k] = winners[k];
    rec[4 * k + 1] = nv + static_cast<uint32_t>(k);
    rec[4 * k + 2] = nt;
    nt += set.cands[winners[k]].new_triangles;
  }
  return nt;
}

// Appends the candidates and footprints a classify pass produced to `out` (footprint offsets shifted past what
// `out` held already). `download(dst_cands, dst_footprint)` copies the device pools into the given spans.
template <class Download>
void append_candidates(CandidateSet& out, const GpuCounters& c, Download&& download) {
  const uint32_t nc = c.v[GDMR_CNT_CANDS], nf = c.v[GDMR_CNT_FOOTPRINT];
  if (nc == 0) return;
  const size_t n0 = out.cands.size(), f0 = out.footprint.size();
  out.cands.resize(n0 + nc);
  out.footprint.resize(f0 + nf);
  download(std::span<Candidate>(out.cands.data() + n0, nc), std::span<uint32_t>(out.footprint.data() + f0, nf));
  if (f0)
    for (size_t i = n0; i < out.cands.size(); ++i) out.cands[i].fp_begin += static_cast<uint32_t>(f0);
}

}  // namespace gdmr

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
// batches so far (ResidentGrowth), over the whole batch, at least 1.5x and at most 16x. The device halts for more
// when that is not enough. Work lists are long enough for any flip round (a round queues at most 4 edges per
// flip, and a flip takes two triangles).
struct ResidentGrowth {
  double per_iteration = 1.5;  // triangles after / before one iteration, from the last batch (a guess before it)
  // After a submit that completed `done` iterations taking the mesh from `before` to `after` triangles.
  void observe(uint64_t before, uint64_t after, uint32_t done) {
    if (done > 0 && before > 0 && after >= before) per_iteration = std::pow(double(after) / double(before), 1.0 / done);
  }
  double headroom(uint32_t iterations) const {
    return std::clamp(std::pow(per_iteration, double(iterations)), 1.5, 16.0);
  }
};
template <class B>
ResidentCapacity reserve_resident(B& b, uint32_t iterations, const ResidentGrowth& growth) {
  const uint64_t nt = b.num_triangles(), nv = b.num_vertices();
  const uint64_t limit = resident_triangle_limit(b.max_dispatch_items());
  if (nt > limit) resident_too_large(nt, limit);
  // At most ~8M triangles of headroom beyond 1.25x: late batches grow far slower than the last one did (H100, Lake
  // Superior 110M: without a bound CUDA held 760 B/triangle, 79 GB), and a batch that needs more halts for it (a
  // growth is one submit on either host: scratch buffers are not copied).
  const double f = std::min(growth.headroom(iterations), std::max(1.25, 1.0 + double(8u << 20) / std::max<uint64_t>(nt, 1)));
  try {
    b.reserve(static_cast<uint32_t>(std::min<double>(nv * f + 1024, GDMR_NONE - 1)),
              static_cast<uint32_t>(std::min<double>(nt * f + 1024, double(limit))));
  } catch (const LimitError&) {
    // Headroom is an optimisation: under a memory budget (--gpu-memory) or a full device, go on with what fits; the
    // device halts for what an iteration really needs, and only that ends the run at the limit.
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
    for (uint32_t k : {GDMR_BUF_WORK_IN, GDMR_BUF_WORK_OUT, GDMR_BUF_WORK_FLAG}) b.ensure(k, 4 * (2 * cap.triangles + 64));
  } catch (const LimitError&) {
    // The batch may then reach only as many triangles as the work lists serve (a growth halt asks for more).
    const uint64_t work = std::min({b.buffer_bytes(GDMR_BUF_WORK_IN), b.buffer_bytes(GDMR_BUF_WORK_OUT),
                                    b.buffer_bytes(GDMR_BUF_WORK_FLAG)}) / 4;
    cap.triangles = std::min(cap.triangles, work > 128 ? (work - 64) / 2 : 0);
  }
  b.ensure(GDMR_BUF_SCAN, 8 * gpu_scan_tiles(cap.triangles));
  // Candidate pools and winner records for a third of the triangles (a classify or a set that needs more halts the
  // batch, which runs again after they grow: cheap early, when meshes are small and poor triangles many).
  try {
    b.ensure(GDMR_BUF_CANDS, 56 * (cap.triangles / 3));
    b.ensure(GDMR_BUF_FOOTPRINT, 4 * 8 * (cap.triangles / 3));
    b.ensure(GDMR_BUF_WINNERS, 16 * (cap.triangles / 3));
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
bool resident_outcome(B& b, const uint32_t* loop, uint32_t& iterations, uint64_t& room, ResidentBatch& out) {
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
      if (c.pools_overflowed()) {  // twice what this classify wanted: the next iterations want more
        b.ensure(GDMR_BUF_CANDS, uint64_t(56) * 2 * c.v[GDMR_CNT_CANDS] + 56);
        b.ensure(GDMR_BUF_FOOTPRINT, uint64_t(4) * 2 * c.v[GDMR_CNT_FOOTPRINT] + 4);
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
                  ahead(loop[GDMR_LOOP_NEED_TRIS], loop[GDMR_LOOP_NT], GDMR_MAX_TRIANGLES));
      } catch (const LimitError&) {  // no room ahead: what this iteration needs, or the limit ends the run
        b.reserve(std::max(loop[GDMR_LOOP_NEED_VERTS], loop[GDMR_LOOP_NV]), std::max(loop[GDMR_LOOP_NEED_TRIS], loop[GDMR_LOOP_NT]));
      }
      // Work lists for the triangles asked for (else the batch's capacity would not rise and it would halt again).
      for (uint32_t k : {GDMR_BUF_WORK_IN, GDMR_BUF_WORK_OUT, GDMR_BUF_WORK_FLAG})
        b.ensure(k, 4 * (2 * uint64_t(std::max(loop[GDMR_LOOP_NEED_TRIS], loop[GDMR_LOOP_NT])) + 64));
      const uint64_t need_w = loop[GDMR_LOOP_NEED_WINNERS];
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
  while (iterations > 0) {
    const ResidentCapacity cap = reserve_resident(b, iterations, growth);
    submit(cap, resident_loop_block(b.num_triangles(), b.num_vertices(), room, stop, cap), iterations, loop.data());
    ++out.submits;
    const uint64_t before = b.num_triangles();
    const size_t done_before = out.iterations.size();
    const bool over = resident_outcome(b, loop.data(), iterations, room, out);
    growth.observe(before, b.num_triangles(), static_cast<uint32_t>(out.iterations.size() - done_before));
    if (over) return;
  }
}

}  // namespace gdmr

namespace gdmr {

// ---- Buffer growth, shared by both hosts ----

// Whether growing buffer `b` must keep its contents. The mesh arrays must; every other growable buffer is scratch
// at every point where the hosts grow it (candidate pools and winner records are rewritten by the pass that asked
// for more, the stamp buffers compare with the current epoch only, so a zero-filled one reads as "never", the
// claims are cleared before a resident batch reads them), and the work list being read (`WORK_IN`) is live only
// while flips are pending (`work_count` > 0). A scratch buffer is reallocated fresh and zero-filled: no copy, and
// the old one goes first, so growth never holds both.
inline bool gpu_buffer_preserved(uint32_t b, uint32_t work_count) {
  switch (b) {
    case GDMR_BUF_POINTS:
    case GDMR_BUF_VERT_KIND:
    case GDMR_BUF_TRI_V:
    case GDMR_BUF_TRI_N:
    case GDMR_BUF_TRI_SEG:
    case GDMR_BUF_TRI_REGION:
    case GDMR_BUF_SEGMENTS:
    case GDMR_BUF_SEG_FLAGS:
    case GDMR_BUF_REGIONS:
    case GDMR_BUF_SIZING:
    case GDMR_BUF_COUNTERS:
    case GDMR_BUF_LOOP: return true;
    case GDMR_BUF_WORK_IN: return work_count > 0;
    default: return false;
  }
}

// ---- Moving the mesh between host and device at bus speed, shared by both hosts ----
//
// A naive fetch (std::vector::resize, then one blocking copy per array from pageable memory) spends most of its
// time in the first touch of the fresh host pages (a page fault and the zero fill per 4 KiB, on one thread) and in
// the driver's own bounce buffer. Here the arrays are sized on several threads at once (with transparent huge
// pages asked for), and the copies go in chunks through a few pinned / host-visible staging slots: while the
// device fills one slot, host threads copy the one before into place. No per-element conversion: the host arrays
// are the device layout.

// One mesh array and the device buffer it comes from or goes to.
struct GpuArrayTransfer {
  uint32_t buffer;
  void* host;
  uint64_t bytes;
};

// The per-vertex and per-triangle arrays of `m` (the ones that grow with the mesh), GDMR_BUF_* order.
inline std::vector<GpuArrayTransfer> gpu_mesh_arrays(Mesh& m) {
  return {{GDMR_BUF_POINTS, m.points.data(), m.points.size() * sizeof(Vec2)},
          {GDMR_BUF_VERT_KIND, m.vert_kind.data(), m.vert_kind.size() * 4},
          {GDMR_BUF_TRI_V, m.tri_v.data(), m.tri_v.size() * 4},
          {GDMR_BUF_TRI_N, m.tri_n.data(), m.tri_n.size() * 4},
          {GDMR_BUF_TRI_SEG, m.tri_seg.data(), m.tri_seg.size() * 4},
          {GDMR_BUF_TRI_REGION, m.tri_region.data(), m.tri_region.size() * 4}};
}

// Below this many bytes a mesh moves with the plain blocking copies (setting up the slots would cost more than
// it saves). GDMR_STAGED_TRANSFER_MIN overrides it (the tests set 0 to send small meshes through the slots).
inline uint64_t gpu_staged_transfer_min_bytes() {
  const char* e = std::getenv("GDMR_STAGED_TRANSFER_MIN");
  return e && *e ? std::strtoull(e, nullptr, 10) : uint64_t(16) << 20;
}

// The staging slots' size for transfers of `total` bytes: an eighth of it, 4 to 64 MiB (GDMR_STAGED_SLOT_BYTES
// sets it, for the tests: small slots make small meshes take many chunks).
inline uint64_t gpu_staging_slot_bytes(uint64_t total) {
  if (const char* e = std::getenv("GDMR_STAGED_SLOT_BYTES"); e && *e)
    return std::max<uint64_t>(256, std::strtoull(e, nullptr, 10) & ~uint64_t(255));
  const uint64_t mib = uint64_t(1) << 20;
  return std::clamp<uint64_t>((total / 8 + mib - 1) & ~(mib - 1), 4 * mib, 64 * mib);
}

// Host threads for the copies (memory bandwidth saturates well before every core of a big host).
inline unsigned gpu_transfer_threads() { return std::clamp(std::thread::hardware_concurrency(), 1u, 8u); }

// Calls f(i) for every i in [0, n), on up to `threads` threads (the calling one among them); rethrows the first
// exception once all have stopped.
template <class F>
void gpu_parallel_for(size_t n, unsigned threads, F&& f) {
  threads = static_cast<unsigned>(std::min<size_t>(threads, n));
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex m;
  auto work = [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
      }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // the others do its share
    }
  work();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// memcpy of a large block on up to `threads` threads (pieces of at least 4 MiB).
inline void gpu_parallel_memcpy(void* dst, const void* src, size_t bytes, unsigned threads) {
  constexpr size_t kPiece = size_t(4) << 20;
  const size_t pieces = std::max<size_t>(1, std::min<size_t>(threads, bytes / kPiece));
  const size_t step = (bytes / pieces + 63) & ~size_t(63);
  gpu_parallel_for(pieces, threads, [&](size_t k) {
    const size_t begin = k * step, end = std::min(bytes, begin + step);
    if (begin < end) std::memcpy(static_cast<char*>(dst) + begin, static_cast<const char*>(src) + begin, end - begin);
  });
}

// Fresh storage for `n` elements of `v`, its old contents dropped (the download overwrites all of it), with
// transparent huge pages asked for where the kernel offers them (one 2 MiB fault instead of 512 small ones).
// Returns the storage's byte range for gpu_prefault.
template <class T>
std::pair<char*, size_t> gpu_fresh_storage(std::vector<T>& v, size_t n) {
  std::vector<T>().swap(v);
  v.reserve(n);
  char* p = reinterpret_cast<char*>(v.data());
#ifdef __linux__
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + n * sizeof(T)) & ~(kHuge - 1);
  if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  return {p, n * sizeof(T)};
}

// Faults in the pages of [p, p + bytes) (allocated, not yet touched) from up to `threads` threads, in 64 MiB
// pieces: the kernel's page faults and zeroing, the bulk of the first touch, then run in parallel, and the zero
// fill std::vector::resize must still do runs over mapped memory at memory speed. Where the kernel lacks
// MADV_POPULATE_WRITE (Linux < 5.14) this does nothing and resize faults the pages in as before.
inline void gpu_prefault(std::span<const std::pair<char*, size_t>> ranges, unsigned threads) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr uintptr_t kPage = 4096, kPiece = uintptr_t(64) << 20;
  struct Piece {
    uintptr_t begin, end;
  };
  std::vector<Piece> pieces;
  for (const auto& [p, bytes] : ranges) {
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kPage - 1);
    for (uintptr_t b = begin; b < end; b += kPiece) pieces.push_back({b, std::min(end, b + kPiece)});
  }
  gpu_parallel_for(pieces.size(), threads, [&](size_t k) {
    (void)madvise(reinterpret_cast<void*>(pieces[k].begin), pieces[k].end - pieces[k].begin, MADV_POPULATE_WRITE);
  });
#else
  (void)ranges;
  (void)threads;
#endif
}

// Sizes the fetch's host arrays for `nv` vertices and `nt` triangles: fresh storage for all six, its pages
// faulted in on `threads` threads, then the six resizes (their zero fill) on six.
inline void gpu_size_mesh_arrays(Mesh& out, uint32_t nv, uint32_t nt, unsigned threads) {
  const size_t n3 = 3 * size_t(nt);
  const std::pair<char*, size_t> ranges[] = {
      gpu_fresh_storage(out.tri_v, n3),   gpu_fresh_storage(out.tri_n, n3),   gpu_fresh_storage(out.tri_seg, n3),
      gpu_fresh_storage(out.points, nv),  gpu_fresh_storage(out.tri_region, nt), gpu_fresh_storage(out.vert_kind, nv)};
  gpu_prefault(ranges, threads);
  gpu_parallel_for(6, threads, [&](size_t k) {
    switch (k) {
      case 0: out.tri_v.resize(n3); break;
      case 1: out.tri_n.resize(n3); break;
      case 2: out.tri_seg.resize(n3); break;
      case 3: out.points.resize(nv); break;
      case 4: out.tri_region.resize(nt); break;
      case 5: out.vert_kind.resize(nv); break;
    }
  });
}

inline uint64_t gpu_transfer_bytes(std::span<const GpuArrayTransfer> arrays) {
  uint64_t total = 0;
  for (const GpuArrayTransfer& a : arrays) total += a.bytes;
  return total;
}

// The chunked, overlapped copies, for either host's staging `X`, which provides: slots() (at least 2),
// slot_bytes(), host(slot) (its mapped / pinned memory), start_download(slot, buffer, offset, bytes) (queues a copy
// of [offset, offset + bytes) of the device buffer into the slot), start_upload(slot, buffer, offset, bytes) (the
// reverse, from what the host wrote into the slot) and wait(slot) (until the slot's copy is done). The chunks
// are issued in order from the calling thread; the host-side copies of a chunk run on `threads` threads while the
// device works on the chunks after it.
struct GpuChunk {
  uint32_t buffer;
  char* host;
  uint64_t offset, bytes;
};
inline std::vector<GpuChunk> gpu_chunks(std::span<const GpuArrayTransfer> arrays, uint64_t chunk) {
  std::vector<GpuChunk> out;
  for (const GpuArrayTransfer& a : arrays)
    for (uint64_t off = 0; off < a.bytes; off += chunk)
      out.push_back({a.buffer, static_cast<char*>(a.host) + off, off, std::min(chunk, a.bytes - off)});
  return out;
}
template <class X>
void gpu_download_arrays(X& x, std::span<const GpuArrayTransfer> arrays, unsigned threads) {
  const std::vector<GpuChunk> chunks = gpu_chunks(arrays, x.slot_bytes());
  const size_t slots = x.slots();
  auto drain = [&](size_t j) {  // chunk j: wait for its slot and copy it into place
    const uint32_t s = static_cast<uint32_t>(j % slots);
    x.wait(s);
    gpu_parallel_memcpy(chunks[j].host, x.host(s), chunks[j].bytes, threads);
  };
  for (size_t i = 0; i < chunks.size(); ++i) {
    if (i >= slots) drain(i - slots);
    x.start_download(static_cast<uint32_t>(i % slots), chunks[i].buffer, chunks[i].offset, chunks[i].bytes);
  }
  for (size_t j = chunks.size() > slots ? chunks.size() - slots : 0; j < chunks.size(); ++j) drain(j);
}
template <class X>
void gpu_upload_arrays(X& x, std::span<const GpuArrayTransfer> arrays, unsigned threads) {
  const std::vector<GpuChunk> chunks = gpu_chunks(arrays, x.slot_bytes());
  const uint32_t slots = x.slots();
  for (size_t i = 0; i < chunks.size(); ++i) {
    const uint32_t s = static_cast<uint32_t>(i % slots);
    if (i >= slots) x.wait(s);  // the slot's previous upload is done: it may be overwritten
    gpu_parallel_memcpy(x.host(s), chunks[i].host, chunks[i].bytes, threads);
    x.start_upload(s, chunks[i].buffer, chunks[i].offset, chunks[i].bytes);
  }
  for (size_t i = chunks.size() > slots ? chunks.size() - slots : 0; i < chunks.size(); ++i)
    x.wait(static_cast<uint32_t>(i % slots));
}

// The mesh's upload and fetch for either host: `slots(total)` returns its staging slots (see above), prepared for
// `total` bytes; `plain(array)` is its blocking copy of one array, for meshes below gpu_staged_transfer_min_bytes().
template <class Slots, class Plain>
void gpu_upload_mesh(Mesh& mesh, Slots&& slots, Plain&& plain) {
  const std::vector<GpuArrayTransfer> arrays = gpu_mesh_arrays(mesh);
  const uint64_t total = gpu_transfer_bytes(arrays);
  if (total == 0 || total < gpu_staged_transfer_min_bytes()) {
    for (const GpuArrayTransfer& a : arrays) plain(a);
    return;
  }
  gpu_upload_arrays(slots(total), arrays, gpu_transfer_threads());
}
// The fetch also sizes the host arrays (on several threads) for `nv` vertices and `nt` triangles.
template <class Slots, class Plain>
void gpu_fetch_mesh(Mesh& out, uint32_t nv, uint32_t nt, Slots&& slots, Plain&& plain) {
  const unsigned threads = gpu_transfer_threads();
  gpu_size_mesh_arrays(out, nv, nt, threads);
  const std::vector<GpuArrayTransfer> arrays = gpu_mesh_arrays(out);
  const uint64_t total = gpu_transfer_bytes(arrays);
  if (total == 0 || total < gpu_staged_transfer_min_bytes()) {
    for (const GpuArrayTransfer& a : arrays) plain(a);
    return;
  }
  gpu_download_arrays(slots(total), arrays, threads);
}

// Grows every per-vertex and per-triangle buffer of either host for `vertices` and `triangles` (b.ensure(buffer,
// bytes) grows one).
template <class B>
void gpu_reserve(B& b, uint32_t vertices, uint32_t triangles) {
  if (triangles > GDMR_MAX_TRIANGLES) throw LimitError("mesh would exceed the 2^30 triangles an edge reference can address");
  for (uint32_t k = 0; k < GDMR_NUM_BUFFERS; ++k) {
    if (kGpuBuffers[k].per == GpuPer::kVertex) b.ensure(k, kGpuBuffers[k].bytes * uint64_t(vertices));
    if (kGpuBuffers[k].per == GpuPer::kTriangle) b.ensure(k, kGpuBuffers[k].bytes * uint64_t(triangles));
  }
}

}  // namespace gdmr
