#include "refine/mis.h"

#include <algorithm>
#include <cstring>
#include <thread>

namespace gdmr {

// The selection order as one 96-bit key, compared as (hi, lo) unsigned: segment splits first (Ruppert's order),
// then larger priority first, then smaller source id — a total order, so the winners do not depend on the order a
// parallel backend emitted the candidates in. Priorities are positive, so their IEEE bits order like the values.
// hi: bit 63 the kind (splits = 0 first), bits 0..62 the inverted priority bits; lo: the source.
MisRecord HostMis::record_of(const Candidate& c, uint32_t index) {
  uint64_t bits;
  const double p = c.priority > 0 ? c.priority : 0.0;
  std::memcpy(&bits, &p, 8);
  MisRecord r;
  r.hi = (uint64_t(c.kind != GDMR_CAND_SPLIT_SEGMENT) << 63) | (~bits & 0x7FFFFFFFFFFFFFFFull);
  r.lo = c.source;
  r.index = index;
  r.fp_begin = c.fp_begin;
  r.fp_count = c.fp_count;
  return r;
}

namespace {

constexpr int kDigitBits = 11;  // 2^11 buckets: the scatter's write streams stay in cache
constexpr int kDigits = (96 + kDigitBits - 1) / kDigitBits;

// Digit d (0 = least significant) of the 96-bit key (hi, lo).
inline uint32_t digit(uint64_t hi, uint32_t lo, int d) {
  const int shift = d * kDigitBits;
  const uint64_t mask = (1u << kDigitBits) - 1;
  if (shift >= 32) return uint32_t((hi >> (shift - 32)) & mask);
  const uint64_t low = (uint64_t(lo) >> shift) | (shift + kDigitBits > 32 ? hi << (32 - shift) : 0);
  return uint32_t(low & mask);
}

// Runs f(part) for part = 0 .. parts-1 on that many threads (the calling thread takes part 0).
template <class F>
void run_parts(unsigned parts, F f) {
  std::vector<std::thread> pool;
  pool.reserve(parts - 1);
  for (unsigned p = 1; p < parts; ++p) pool.emplace_back(f, p);
  f(0u);
  for (std::thread& t : pool) t.join();
}

unsigned sort_threads(size_t n) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::clamp<size_t>(n / 65536, 1, std::min(hw, 16u)));
}

}  // namespace

// LSD radix sort of the records themselves (not of indices into them: every pass then reads sequentially), one
// stable counting pass per 11-bit digit, skipping digits on which all keys agree (the high bits of the priorities
// usually do). Large sets are split into contiguous parts, one thread each: every part counts its digits, the
// counts are laid out bucket by bucket and part by part, and each part scatters its records in order, which is
// exactly the serial stable pass — the result does not depend on the number of threads. Stable passes keep equal
// keys in emission order, as the comparison sort for small sets does.
void sort_mis_records(std::vector<MisRecord>& recs, std::vector<MisRecord>& tmp) {
  const size_t n = recs.size();
  if (n < 4096) {
    std::sort(recs.begin(), recs.end(), [](const MisRecord& x, const MisRecord& y) {
      return x.hi != y.hi ? x.hi < y.hi : x.lo != y.lo ? x.lo < y.lo : x.index < y.index;
    });
    return;
  }
  uint64_t hi_and = ~0ull, hi_or = 0;
  uint32_t lo_and = ~0u, lo_or = 0;
  for (const MisRecord& r : recs) {
    hi_and &= r.hi;
    hi_or |= r.hi;
    lo_and &= r.lo;
    lo_or |= r.lo;
  }
  tmp.resize(n);
  const unsigned parts = sort_threads(n);
  const size_t buckets = size_t(1) << kDigitBits;
  std::vector<uint32_t> count(parts * buckets);  // count[part * buckets + bucket], then its first output slot
  auto range = [&](unsigned p) { return std::pair<size_t, size_t>(n * p / parts, n * (p + 1) / parts); };
  for (int d = 0; d < kDigits; ++d) {
    if (digit(hi_and, lo_and, d) == digit(hi_or, lo_or, d)) continue;  // every key has the same digit
    run_parts(parts, [&](unsigned p) {
      uint32_t* c = count.data() + size_t(p) * buckets;
      std::fill(c, c + buckets, 0);
      const auto [b, e] = range(p);
      for (size_t i = b; i < e; ++i) ++c[digit(recs[i].hi, recs[i].lo, d)];
    });
    uint32_t sum = 0;
    for (size_t k = 0; k < buckets; ++k)
      for (unsigned p = 0; p < parts; ++p) {
        uint32_t& c = count[size_t(p) * buckets + k];
        const uint32_t here = c;
        c = sum;
        sum += here;
      }
    run_parts(parts, [&](unsigned p) {
      uint32_t* c = count.data() + size_t(p) * buckets;
      const auto [b, e] = range(p);
      for (size_t i = b; i < e; ++i) tmp[c[digit(recs[i].hi, recs[i].lo, d)]++] = recs[i];
    });
    recs.swap(tmp);
  }
}

const std::vector<uint32_t>& HostMis::select(const CandidateSet& set, uint32_t num_triangles) {
  // One bit per triangle: 2 MiB at 16M triangles stays in cache, where the greedy pass's random probes land.
  taken_.assign((size_t(num_triangles) + 63) / 64, 0);
  const size_t n = set.cands.size();
  recs_.resize(n);
  const unsigned parts = sort_threads(n);
  run_parts(parts, [&](unsigned p) {
    for (size_t i = n * p / parts, e = n * (p + 1) / parts; i < e; ++i)
      recs_[i] = record_of(set.cands[i], static_cast<uint32_t>(i));
  });
  sort_mis_records(recs_, tmp_);
  winners_.clear();
  const uint32_t* fp_pool = set.footprint.data();
  constexpr size_t kAhead = 16;  // prefetch the footprint of the candidate this many places ahead
  for (size_t k = 0; k < n; ++k) {
    if (k + kAhead < n) __builtin_prefetch(fp_pool + recs_[k + kAhead].fp_begin);
    const MisRecord& r = recs_[k];
    const uint32_t* fp = fp_pool + r.fp_begin;
    bool free = true;
    for (uint32_t i = 0; i < r.fp_count && free; ++i) free = !((taken_[fp[i] >> 6] >> (fp[i] & 63)) & 1);
    if (!free) continue;
    for (uint32_t i = 0; i < r.fp_count; ++i) taken_[fp[i] >> 6] |= uint64_t(1) << (fp[i] & 63);
    winners_.push_back(r.index);
  }
  return winners_;
}

uint64_t ClaimMis::claim_key(const Candidate& c) {
  uint64_t bits;
  const double p = c.priority > 0 ? c.priority : 0.0;
  std::memcpy(&bits, &p, 8);
  return (uint64_t(c.kind == GDMR_CAND_SPLIT_SEGMENT) << 63) | ((bits >> 32) << 32) | uint64_t(~c.source);
}

void ClaimMis::order_winners(const CandidateSet& set, std::vector<uint32_t>& winners) {
  // Winners' footprints are disjoint, so their first triangles are distinct and the order is total.
  static thread_local std::vector<MisRecord> recs, tmp;
  recs.resize(winners.size());
  for (size_t k = 0; k < winners.size(); ++k) {
    const Candidate& c = set.cands[winners[k]];
    recs[k] = {set.footprint[c.fp_begin], 0, winners[k], 0, 0};
  }
  sort_mis_records(recs, tmp);
  for (size_t k = 0; k < winners.size(); ++k) winners[k] = recs[k].index;
}

const std::vector<uint32_t>& ClaimMis::select(const CandidateSet& set, uint32_t num_triangles) {
  claim_.assign(num_triangles, 0);
  const size_t n = set.cands.size();
  for (size_t c = 0; c < n; ++c) {  // pass 1 (mis_claim): the largest key takes each triangle
    const Candidate& k = set.cands[c];
    const uint64_t key = claim_key(k);
    for (uint32_t i = 0; i < k.fp_count; ++i) {
      uint64_t& slot = claim_[set.footprint[k.fp_begin + i]];
      slot = std::max(slot, key);
    }
  }
  winners_.clear();
  for (size_t c = 0; c < n; ++c) {  // pass 2 (mis_check): a candidate holding all its triangles wins
    const Candidate& k = set.cands[c];
    const uint64_t key = claim_key(k);
    bool all = k.fp_count > 0;  // (every classify pass gives a footprint; one without could not be ordered)
    for (uint32_t i = 0; i < k.fp_count && all; ++i) all = claim_[set.footprint[k.fp_begin + i]] == key;
    if (all) winners_.push_back(static_cast<uint32_t>(c));
  }
  order_winners(set, winners_);
  return winners_;
}

}  // namespace gdmr
