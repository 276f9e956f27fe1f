#include "refine/mis.h"

#include <algorithm>
#include <numeric>

namespace gdmr {

const std::vector<uint32_t>& HostMis::select(const CandidateSet& set, uint32_t num_triangles) {
  if (stamp_.size() < num_triangles) stamp_.resize(num_triangles, 0);
  if (++round_ == 0) {  // stamp wrapped: clear so old claims cannot alias
    std::fill(stamp_.begin(), stamp_.end(), 0);
    round_ = 1;
  }
  order_.resize(set.cands.size());
  std::iota(order_.begin(), order_.end(), 0u);
  // Segment splits before circumcentres (Ruppert's order), then worst first, then by source id, so the order
  // is total and does not depend on the order a (parallel) backend emitted the candidates in.
  std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
    const Candidate &x = set.cands[a], &y = set.cands[b];
    if (x.kind != y.kind) return x.kind < y.kind;
    if (x.priority != y.priority) return x.priority > y.priority;
    return x.source < y.source;
  });
  winners_.clear();
  for (uint32_t c : order_) {
    const Candidate& k = set.cands[c];
    const uint32_t* fp = set.footprint.data() + k.fp_begin;
    bool free = true;
    for (uint32_t i = 0; i < k.fp_count && free; ++i) free = stamp_[fp[i]] != round_;
    if (!free) continue;
    for (uint32_t i = 0; i < k.fp_count; ++i) stamp_[fp[i]] = round_;
    winners_.push_back(c);
  }
  return winners_;
}

}  // namespace gdmr
