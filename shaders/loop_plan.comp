#version 460
#extension GL_GOOGLE_include_directive : require
/* The GPU-resident loop's control (one invocation): between two passes it reads what the last one counted and
 * writes the next passes' dispatch slots, so a whole iteration — classify subsegments, classify triangles when
 * none is encroached, claim MIS, slot allocation, insert, flip rounds — runs without the host. The decisions are
 * those of the refinement driver (src/engine/refine/driver.cpp Refiner::iterate) with the device MIS; pc.n is the
 * step (GDMR_PLAN_*). */
#include "mesh.glsl"
#include "loop.glsl"

layout(local_size_x = 1) in;

uint counter(uint c) { return at_u(g_counters, c).v[0]; }
void clear_counters() {
  for (uint c = 0u; c < GDMR_NUM_COUNTERS; ++c) at_u(g_counters, c).v[0] = 0u;
}
/* The flip work list: never more than the capacity the host gave (a flip queues 4 edges, a winner at most 6, and
 * both bounds are checked before inserting), so an overflow here is a bug and stops the loop. */
bool work_overflowed() {
  if ((counter(GDMR_CNT_OVERFLOW) & 4u) == 0u) return false;
  halt(GDMR_HALT_ERROR);
  return true;
}

void main() {
  bind_buffers();
  uint step = pc.n;
  if (loop_halted()) {
    clear_slots();
    return;
  }
  uint nt = loop_get(GDMR_LOOP_NT);
  if (step == GDMR_PLAN_BEGIN) {
    for (uint f = 0u; f < GDMR_STAT_WORDS; ++f) stat_set(f, 0u);
    clear_counters();
    clear_slots();
    set_slot(GDMR_SLOT_TRIS, nt, 128u);
    set_slot(GDMR_SLOT_SCAN, nt, GDMR_SCAN_TILE);
    loop_set(GDMR_LOOP_CAPPED, 0u);
    loop_set(GDMR_LOOP_WINNERS, 0u);
  } else if (step == GDMR_PLAN_SEGMENTS) {
    if ((counter(GDMR_CNT_OVERFLOW) & 1u) != 0u) {
      halt(GDMR_HALT_GROW);
      return;
    }
    uint cands = counter(GDMR_CNT_CANDS);
    stat_set(GDMR_STAT_SEGMENT_PHASE, cands > 0u ? 1u : 0u);
    set_slot(GDMR_SLOT_CLASSIFY, cands > 0u ? 0u : nt, 128u);
  } else if (step == GDMR_PLAN_TRIANGLES) {
    if ((counter(GDMR_CNT_OVERFLOW) & 1u) != 0u) {
      halt(GDMR_HALT_GROW);
      return;
    }
    uint cands = counter(GDMR_CNT_CANDS);
    stat_set(GDMR_STAT_CANDIDATES, cands);
    if (stat_get(GDMR_STAT_SEGMENT_PHASE) == 0u) {
      stat_set(GDMR_STAT_POOR, counter(GDMR_CNT_POOR));
      stat_set(GDMR_STAT_POOR_AREA, counter(GDMR_CNT_POOR_AREA));
      stat_set(GDMR_STAT_EXEMPT, counter(GDMR_CNT_EXEMPT));
      stat_set(GDMR_STAT_REJECTED, counter(GDMR_CNT_REJECTED));
      stat_set(GDMR_STAT_WORST_RATIO, counter(GDMR_CNT_WORST_RATIO));
      stat_set(GDMR_STAT_QSUM_LO, counter(GDMR_CNT_QSUM_LO));
      stat_set(GDMR_STAT_QSUM_HI, counter(GDMR_CNT_QSUM_HI));
      /* The driver's mean-quality stop, the same arithmetic as census_from_counters (refine/gpu_host.h). */
      double stop = packDouble2x32(uvec2(loop_get(GDMR_LOOP_STOP_LO), loop_get(GDMR_LOOP_STOP_HI)));
      uint64_t qsum = packUint2x32(uvec2(counter(GDMR_CNT_QSUM_LO), counter(GDMR_CNT_QSUM_HI)));
      double mean = nt > 0u ? double(qsum) / GDMR_QUALITY_SCALE /* 2^24: exact as a float literal */ / double(nt) : 0.0LF;
      if (stop > 0.0LF && mean >= stop) {
        halt(GDMR_HALT_MEAN_QUALITY);
        return;
      }
    }
    if (cands == 0u) {
      halt(GDMR_HALT_CONVERGED);
      return;
    }
    set_slot(GDMR_SLOT_CANDS, cands, 128u);
  } else if (step == GDMR_PLAN_EMITTED) {
    /* scan_tiles counted the winners and checked the room; scan_emit wrote their records. */
    uint w = loop_get(GDMR_LOOP_WINNERS);
    uint nt_new = loop_get(GDMR_LOOP_NEED_TRIS);
    if (loop_get(GDMR_LOOP_CAPPED) != 0u) {
      nt_new = nt;
      if (w > 0u) nt_new = at_u(g_winners, 4u * (w - 1u) + 2u).v[0] + at_c(g_cands, at_u(g_winners, 4u * (w - 1u)).v[0]).v[0].new_triangles;
    }
    stat_set(GDMR_STAT_WINNERS, w);
    loop_set(GDMR_LOOP_NT, nt_new);
    loop_set(GDMR_LOOP_NV, loop_get(GDMR_LOOP_NV) + w);
    clear_counters();
    set_slot(GDMR_SLOT_CANDS, 0u, 1u);
    set_slot(GDMR_SLOT_WINNERS, w, 128u);
  } else if (step == GDMR_PLAN_INSERTED || step == GDMR_PLAN_FLIPPED) {
    if (work_overflowed()) return;
    uint work = counter(GDMR_CNT_WORK_OUT);
    if (step == GDMR_PLAN_FLIPPED) {
      stat_set(GDMR_STAT_FLIPS, stat_get(GDMR_STAT_FLIPS) + counter(GDMR_CNT_FLIPS));
      if (counter(GDMR_CNT_FLIPPABLE) == 0u) work = 0u;  /* as the host's flip loop: no flippable edge, done */
      else stat_set(GDMR_STAT_ROUNDS, stat_get(GDMR_STAT_ROUNDS) + 1u);
    }
    clear_counters();
    set_slot(GDMR_SLOT_WINNERS, 0u, 1u);
    set_slot(GDMR_SLOT_WORK, work, 128u);
  } else if (step == GDMR_PLAN_END) {
    stat_set(GDMR_STAT_TRIANGLES, nt);
    uint room = loop_get(GDMR_LOOP_ROOM);
    if (room != GDMR_NONE) loop_set(GDMR_LOOP_ROOM, room - loop_get(GDMR_LOOP_WINNERS));
    loop_set(GDMR_LOOP_DONE, loop_get(GDMR_LOOP_DONE) + 1u);
    uint pending = at_u(g_loop, 4u * GDMR_SLOT_WORK + 3u).v[0];
    loop_set(GDMR_LOOP_PENDING_WORK, pending);
    if (pending > 0u) halt(GDMR_HALT_FLIPS);
    else if (loop_get(GDMR_LOOP_CAPPED) != 0u) halt(GDMR_HALT_STEINER);
  }
}
