#include "refine/mis.h"

#include <algorithm>
#include <cstring>

namespace gdmr {
// The selection order as one 96-bit key, compared as (hi, lo) unsigned: segment splits first (Ruppert's order),
// then larger priority first, then smaller source id — a total order, so the winners do not depend on the order a
// parallel backend emitted the candidates in. Priorities are positive, so their IEEE bits order like the values.
// hi: bit 63 the kind (splits = 0 first), bits 0..62 the inverted priority bits; lo: the source.
HostMis::SortKey HostMis::key_of(const Candidate& c) {
  uint64_t bits;
  const double p = c.priority > 0 ? c.priority : 0.0;
  std::memcpy(&bits, &p, 8);
  return {(uint64_t(c.kind != GDMR_CAND_SPLIT_SEGMENT) << 63) | (~bits & 0x7FFFFFFFFFFFFFFFull), c.source};
}

// One stable counting-sort pass of `order` on the 16-bit digit `d` (0 = lowest) of the keys.
void HostMis::radix_pass(const std::vector<SortKey>& keys, std::vector<uint32_t>& order, std::vector<uint32_t>& tmp, int d) {
  auto digit = [&](uint32_t i) -> uint32_t {
    const SortKey& k = keys[i];
    return d < 2 ? (k.lo >> (16 * d)) & 0xFFFF : (k.hi >> (16 * (d - 2))) & 0xFFFF;
  };
  static thread_local std::vector<uint32_t> count;
  count.assign(65537, 0);
  for (uint32_t i : order) ++count[digit(i) + 1];
  for (size_t b = 0; b < 65536; ++b)
    if (count[b + 1] == order.size()) return;  // every key has the same digit: nothing to reorder
  for (size_t b = 1; b <= 65536; ++b) count[b] += count[b - 1];
  tmp.resize(order.size());
  for (uint32_t i : order) tmp[count[digit(i)]++] = i;
  order.swap(tmp);
}

const std::vector<uint32_t>& HostMis::select(const CandidateSet& set, uint32_t num_triangles) {
  if (stamp_.size() < num_triangles) stamp_.resize(num_triangles, 0);
  if (++round_ == 0) {  // stamp wrapped: clear so old claims cannot alias
    std::fill(stamp_.begin(), stamp_.end(), 0);
    round_ = 1;
  }
  const size_t n = set.cands.size();
  keys_.resize(n);
  order_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    keys_[i] = key_of(set.cands[i]);
    order_[i] = static_cast<uint32_t>(i);
  }
  // LSD radix sort, least significant digit first, each pass stable: O(n) where a comparison sort was the
  // selector's bottleneck at millions of candidates. Its 2^16-bucket passes cost a fixed ~0.1 ms, so small sets
  // take a comparison sort on the same key (the order is total, so both give the same result).
  if (n < 4096) {
    std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
      const SortKey &x = keys_[a], &y = keys_[b];
      return x.hi != y.hi ? x.hi < y.hi : x.lo < y.lo;
    });
  } else {
    for (int d = 0; d < 6; ++d) radix_pass(keys_, order_, tmp_, d);
  }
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
