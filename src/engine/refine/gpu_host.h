// Host-side pieces every GPU backend shares, so the Vulkan and CUDA hosts cannot drift apart: the counter block
// the passes fill (layout.h GDMR_CNT_*), the census read from it, the winner records with slots allocated in the
// serial reference's order, appending downloaded candidates to a CandidateSet, the buffer table's element sizes and
// initial counts, and the pass scalars derived from the options.
#pragma once
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <functional>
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

#include "../core/error.h"
#include "../core/layout.h"
#include "backend.h"
#include "candidates.h"
#include "../core/refine_options.h"
#include "rule_params.h"
#include "sizing_field.h"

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
         (opt.no_boundary_steiner >= 2 ? GDMR_PF_NO_SEGMENT : 0u) | (opt.sizing ? GDMR_PF_SIZING : 0u) | (opt.graded() ? GDMR_PF_GRADED : 0u) |
         (opt.star_search_on() ? GDMR_PF_STAR_SEARCH : 0u);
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

// The resident loop's host side and the transfers, in their own files.
#include "gpu_resident_host.h"
#include "gpu_transfer.h"
