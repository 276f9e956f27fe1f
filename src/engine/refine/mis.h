// Host-side maximal independent set (the paper's method): greedy over candidates in a deterministic priority
// order (segment splits first, then priority descending, then source id), taking a candidate when none of its footprint triangles is
// taken yet. The result is maximal: every rejected candidate shares a triangle with a winner.
#pragma once
#include <cstdint>
#include <vector>

#include "refine/candidates.h"

namespace gdmr {

class HostMis {
 public:
  // Returns the winners' indices into set.cands, in the order they were taken.
  const std::vector<uint32_t>& select(const CandidateSet& set, uint32_t num_triangles);

 private:
  std::vector<uint32_t> stamp_;  // per triangle: round in which it was claimed
  std::vector<uint32_t> order_, tmp_, winners_;
  // Selection order as one key compared as (hi, lo) unsigned; see mis.cpp.
  struct SortKey {
    uint64_t hi;
    uint32_t lo;
  };
  std::vector<SortKey> keys_;
  static SortKey key_of(const Candidate& c);
  static void radix_pass(const std::vector<SortKey>& keys, std::vector<uint32_t>& order, std::vector<uint32_t>& tmp, int d);
  uint32_t round_ = 0;
};

}  // namespace gdmr
