// Host-side maximal independent set (the paper's method): greedy over candidates in a deterministic priority
// order (segment splits first, then priority descending, then source id), taking a candidate when none of its footprint triangles is
// taken yet. The result is maximal: every rejected candidate shares a triangle with a winner.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

#include "candidates.h"

namespace gdmr {

// A candidate's place in a selection order, with what the greedy pass needs (so that pass reads sorted records in
// order instead of jumping into the candidate array). Sorted by (hi, lo, position) ascending.
struct MisRecord {
  uint64_t hi;
  uint32_t lo, index, fp_begin, fp_count;
};
// Stable LSD radix sort by (hi, lo), over the host's cores for large sets; the result does not depend on the
// number of threads (mis.cpp).
void sort_mis_records(std::vector<MisRecord>& recs, std::vector<MisRecord>& tmp);

class HostMis {
 public:
  // Returns the winners' indices into set.cands, in the order they were taken.
  const std::vector<uint32_t>& select(const CandidateSet& set, uint32_t num_triangles);

 private:
  static MisRecord record_of(const Candidate& c, uint32_t index);
  std::vector<uint64_t> taken_;  // one bit per triangle: claimed by a winner of this round
  std::vector<MisRecord> recs_, tmp_;
  std::vector<uint32_t> winners_;
};

// The device-side MIS (--mis device, issue 6), as the serial reference the GPU passes are tested against: every
// candidate claims its footprint triangles with its key (claim_key, layout.h), the largest key holding each
// triangle; a candidate that holds its whole footprint wins. One round: an independent set, not a maximal one (a
// candidate can lose to a claimant that itself loses elsewhere), but found in two parallel passes with no order.
// The winners are returned in the order of their footprints' first triangles (the located triangle: distinct for
// disjoint footprints), the order every backend allocates their slots in, so all backends build the same mesh. On
// the GPU that order comes from a scan over the triangles (scan_reduce / scan_tiles / scan_emit), no sort.
class ClaimMis {
 public:
  static uint64_t claim_key(const Candidate& c);
  const std::vector<uint32_t>& select(const CandidateSet& set, uint32_t num_triangles);
  // Puts winners (indices into set.cands) in the order of their first footprint triangles.
  static void order_winners(const CandidateSet& set, std::vector<uint32_t>& winners);

 private:
  std::vector<uint64_t> claim_;
  std::vector<uint32_t> winners_;
};

}  // namespace gdmr
