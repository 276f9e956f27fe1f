// The GPU-resident loop's device side for the CUDA passes: the control step between passes (shaders/loop_plan.comp)
// and the slot-allocation scan (shaders/scan.glsl, scan_reduce / scan_tiles / scan_emit.comp), decision for
// decision, over the same state block (core/layout.h, "The GPU-resident loop").
#pragma once
#include "backends/cuda/cuda_mesh.cuh"

namespace gdmr::cuda {

constexpr u32 kScanGroup = 256;      // threads per scan block
constexpr u32 kScanPerThread = 8;    // consecutive triangles per thread
static_assert(kScanGroup * kScanPerThread == GDMR_SCAN_TILE, "a scan block covers one tile");

// ---- The state block (shaders/loop.glsl) ----
__device__ inline bool loop_halted(const DeviceMesh& m) { return m.loop[GDMR_LOOP_HALT] != GDMR_HALT_NONE; }
__device__ inline void set_slot(const DeviceMesh& m, u32 s, u32 n, u32 local_size) {
  m.loop[4u * s] = (n + local_size - 1u) / local_size;
  m.loop[4u * s + 1u] = 1u;
  m.loop[4u * s + 2u] = 1u;
  m.loop[4u * s + 3u] = n;
}
__device__ inline void clear_slots(const DeviceMesh& m) {
  for (u32 s = 0u; s < GDMR_NUM_SLOTS; ++s) set_slot(m, s, 0u, 1u);
}
__device__ inline void halt(const DeviceMesh& m, u32 why) {
  m.loop[GDMR_LOOP_HALT] = why;
  clear_slots(m);
}
__device__ inline u32& stat(const DeviceMesh& m, u32 field) {
  return m.loop[GDMR_LOOP_STATS + GDMR_STAT_WORDS * m.loop[GDMR_LOOP_DONE] + field];
}

// ---- loop_plan.comp (one thread) ----
__device__ inline void clear_counters(const DeviceMesh& m) {
  for (u32 c = 0u; c < GDMR_NUM_COUNTERS; ++c) m.counters[c] = 0u;
}

__device__ inline void loop_plan(const DeviceMesh& m, u32 step) {
  if (loop_halted(m)) {
    clear_slots(m);
    return;
  }
  u32* const cnt = m.counters;
  const u32 nt = m.loop[GDMR_LOOP_NT];
  if (step == GDMR_PLAN_BEGIN) {
    for (u32 f = 0u; f < GDMR_STAT_WORDS; ++f) stat(m, f) = 0u;
    clear_counters(m);
    clear_slots(m);
    set_slot(m, GDMR_SLOT_TRIS, nt, 128u);
    set_slot(m, GDMR_SLOT_SCAN, nt, GDMR_SCAN_TILE);
    m.loop[GDMR_LOOP_CAPPED] = 0u;
    m.loop[GDMR_LOOP_WINNERS] = 0u;
  } else if (step == GDMR_PLAN_SEGMENTS) {
    if (cnt[GDMR_CNT_OVERFLOW] & 1u) return halt(m, GDMR_HALT_GROW);
    const u32 cands = cnt[GDMR_CNT_CANDS];
    stat(m, GDMR_STAT_SEGMENT_PHASE) = cands > 0u ? 1u : 0u;
    set_slot(m, GDMR_SLOT_CLASSIFY, cands > 0u ? 0u : nt, 128u);
  } else if (step == GDMR_PLAN_TRIANGLES) {
    if (cnt[GDMR_CNT_OVERFLOW] & 1u) return halt(m, GDMR_HALT_GROW);
    const u32 cands = cnt[GDMR_CNT_CANDS];
    stat(m, GDMR_STAT_CANDIDATES) = cands;
    if (stat(m, GDMR_STAT_SEGMENT_PHASE) == 0u) {
      stat(m, GDMR_STAT_POOR) = cnt[GDMR_CNT_POOR];
      stat(m, GDMR_STAT_POOR_AREA) = cnt[GDMR_CNT_POOR_AREA];
      stat(m, GDMR_STAT_EXEMPT) = cnt[GDMR_CNT_EXEMPT];
      stat(m, GDMR_STAT_REJECTED) = cnt[GDMR_CNT_REJECTED];
      stat(m, GDMR_STAT_WORST_RATIO) = cnt[GDMR_CNT_WORST_RATIO];
      stat(m, GDMR_STAT_QSUM_LO) = cnt[GDMR_CNT_QSUM_LO];
      stat(m, GDMR_STAT_QSUM_HI) = cnt[GDMR_CNT_QSUM_HI];
      const double stop = __hiloint2double(static_cast<int>(m.loop[GDMR_LOOP_STOP_HI]), static_cast<int>(m.loop[GDMR_LOOP_STOP_LO]));
      const u64 qsum = static_cast<u64>(cnt[GDMR_CNT_QSUM_LO]) | (static_cast<u64>(cnt[GDMR_CNT_QSUM_HI]) << 32);
      const double mean = nt > 0u ? static_cast<double>(qsum) / GDMR_QUALITY_SCALE / static_cast<double>(nt) : 0.0;
      if (stop > 0.0 && mean >= stop) return halt(m, GDMR_HALT_MEAN_QUALITY);
    }
    if (cands == 0u) return halt(m, GDMR_HALT_CONVERGED);
    set_slot(m, GDMR_SLOT_CANDS, cands, 128u);
  } else if (step == GDMR_PLAN_EMITTED) {
    const u32 w = m.loop[GDMR_LOOP_WINNERS];
    u32 nt_new = m.loop[GDMR_LOOP_NEED_TRIS];
    if (m.loop[GDMR_LOOP_CAPPED] != 0u) {
      nt_new = nt;
      if (w > 0u) nt_new = m.winners[4u * (w - 1u) + 2u] + m.cands[m.winners[4u * (w - 1u)]].new_triangles;
    }
    stat(m, GDMR_STAT_WINNERS) = w;
    m.loop[GDMR_LOOP_NT] = nt_new;
    m.loop[GDMR_LOOP_NV] += w;
    clear_counters(m);
    set_slot(m, GDMR_SLOT_CANDS, 0u, 1u);
    set_slot(m, GDMR_SLOT_WINNERS, w, 128u);
  } else if (step == GDMR_PLAN_INSERTED || step == GDMR_PLAN_FLIPPED) {
    if (cnt[GDMR_CNT_OVERFLOW] & 4u) return halt(m, GDMR_HALT_ERROR);
    u32 work = cnt[GDMR_CNT_WORK_OUT];
    if (step == GDMR_PLAN_FLIPPED) {
      stat(m, GDMR_STAT_FLIPS) += cnt[GDMR_CNT_FLIPS];
      if (cnt[GDMR_CNT_FLIPPABLE] == 0u) work = 0u;
      else stat(m, GDMR_STAT_ROUNDS) += 1u;
    }
    clear_counters(m);
    set_slot(m, GDMR_SLOT_WINNERS, 0u, 1u);
    set_slot(m, GDMR_SLOT_WORK, work, 128u);
  } else if (step == GDMR_PLAN_END) {
    stat(m, GDMR_STAT_TRIANGLES) = nt;
    const u32 room = m.loop[GDMR_LOOP_ROOM];
    if (room != GDMR_NONE) m.loop[GDMR_LOOP_ROOM] = room - m.loop[GDMR_LOOP_WINNERS];
    m.loop[GDMR_LOOP_DONE] += 1u;
    const u32 pending = m.loop[4u * GDMR_SLOT_WORK + 3u];
    m.loop[GDMR_LOOP_PENDING_WORK] = pending;
    if (pending > 0u) halt(m, GDMR_HALT_FLIPS);
    else if (m.loop[GDMR_LOOP_CAPPED] != 0u) halt(m, GDMR_HALT_STEINER);
  }
}

// ---- scan.glsl ----
struct ScanPair {
  u32 x, y;  // winners, triangles they append
};
__device__ inline ScanPair operator+(ScanPair a, ScanPair b) { return {a.x + b.x, a.y + b.y}; }

__device__ inline ScanPair thread_sums(const DeviceMesh& m, u32 tile, u32 lid, u32 n) {
  ScanPair sum{0u, 0u};
  const u32 t0 = tile * GDMR_SCAN_TILE + lid * kScanPerThread;
  for (u32 k = 0u; k < kScanPerThread; ++k) {
    const u32 t = t0 + k;
    if (t >= n) break;
    const u32 a = m.win_at[t];
    if (a != 0u) sum = sum + ScanPair{1u, m.cands[a - 1u].new_triangles};
  }
  return sum;
}

// Exclusive prefix sums over the block (every thread calls it); `total` gets the block's sum.
__device__ inline ScanPair block_exclusive_scan(ScanPair v, u32 lid, ScanPair& total) {
  __shared__ ScanPair s[kScanGroup];
  s[lid] = v;
  __syncthreads();
  for (u32 off = 1u; off < kScanGroup; off <<= 1u) {
    const ScanPair add = lid >= off ? s[lid - off] : ScanPair{0u, 0u};
    __syncthreads();
    s[lid] = s[lid] + add;
    __syncthreads();
  }
  total = s[kScanGroup - 1u];
  const ScanPair inclusive = s[lid];
  __syncthreads();
  return {inclusive.x - v.x, inclusive.y - v.y};
}

__device__ inline void scan_reduce_tile(const DeviceMesh& m, u32 tile) {
  ScanPair total;
  block_exclusive_scan(thread_sums(m, tile, threadIdx.x, m.n), threadIdx.x, total);
  if (threadIdx.x == 0u) {
    m.scan[2u * tile] = total.x;
    m.scan[2u * tile + 1u] = total.y;
  }
}

// scan_tiles.comp: one block.
__device__ inline void scan_tiles(const DeviceMesh& m) {
  if (loop_halted(m)) return;
  const u32 lid = threadIdx.x;
  const u32 nt = m.loop[GDMR_LOOP_NT];
  const u32 tiles = (nt + GDMR_SCAN_TILE - 1u) / GDMR_SCAN_TILE;
  ScanPair carry{0u, 0u};
  for (u32 base = 0u; base < tiles; base += kScanGroup) {
    const u32 tile = base + lid;
    const ScanPair v = tile < tiles ? ScanPair{m.scan[2u * tile], m.scan[2u * tile + 1u]} : ScanPair{0u, 0u};
    ScanPair total;
    const ScanPair off = block_exclusive_scan(v, lid, total) + carry;
    if (tile < tiles) {
      m.scan[2u * tile] = off.x;
      m.scan[2u * tile + 1u] = off.y;
    }
    carry = carry + total;
  }
  if (lid != 0u) return;
  const u32 room = m.loop[GDMR_LOOP_ROOM];
  const u32 w = min(carry.x, room);
  const u32 need_tris = nt + carry.y, need_verts = m.loop[GDMR_LOOP_NV] + w;
  m.loop[GDMR_LOOP_NEED_TRIS] = need_tris;
  m.loop[GDMR_LOOP_NEED_VERTS] = need_verts;
  m.loop[GDMR_LOOP_NEED_WINNERS] = w;
  if (need_tris > m.loop[GDMR_LOOP_CAP_TRIS] || need_verts > m.loop[GDMR_LOOP_CAP_VERTS] ||
      w > m.loop[GDMR_LOOP_CAP_WINNERS] || 6u * w > m.loop[GDMR_LOOP_CAP_WORK] || need_tris > GDMR_MAX_TRIANGLES)
    return halt(m, GDMR_HALT_GROW);
  m.loop[GDMR_LOOP_WINNERS] = w;
  m.loop[GDMR_LOOP_CAPPED] = carry.x > room ? 1u : 0u;
}

__device__ inline void scan_emit_tile(const DeviceMesh& m, u32 tile) {
  const u32 lid = threadIdx.x, n = m.n;
  ScanPair total;
  ScanPair at = block_exclusive_scan(thread_sums(m, tile, lid, n), lid, total) + ScanPair{m.scan[2u * tile], m.scan[2u * tile + 1u]};
  const u32 w = m.loop[GDMR_LOOP_WINNERS], nv = m.loop[GDMR_LOOP_NV];
  u32* const rec = const_cast<u32*>(m.winners);
  const u32 t0 = tile * GDMR_SCAN_TILE + lid * kScanPerThread;
  for (u32 k = 0u; k < kScanPerThread; ++k) {
    const u32 t = t0 + k;
    if (t >= n) break;
    m.mis_claim[t] = 0ull;
    const u32 a = m.win_at[t];
    if (a == 0u) continue;
    m.win_at[t] = 0u;
    if (at.x < w) {
      rec[4u * at.x] = a - 1u;
      rec[4u * at.x + 1u] = nv + at.x;
      rec[4u * at.x + 2u] = n + at.y;
      rec[4u * at.x + 3u] = 0u;
    }
    at = at + ScanPair{1u, m.cands[a - 1u].new_triangles};
  }
}

}  // namespace gdmr::cuda
