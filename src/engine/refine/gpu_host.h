// Host-side pieces every GPU backend shares, so the Vulkan and CUDA hosts cannot drift apart: the counter block
// the passes fill (layout.h GDMR_CNT_*), the census read from it, the winner records with slots allocated in the
// serial reference's order, and appending downloaded candidates to a CandidateSet.
#pragma once
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/layout.h"
#include "refine/backend.h"
#include "refine/candidates.h"

namespace gdmr {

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
