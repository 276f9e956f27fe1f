#version 460
#extension GL_GOOGLE_include_directive : require
/* Slot allocation, pass 3 (scan.glsl): each winner's record (candidate, new vertex, first new triangle, 0) at its
 * place in triangle order, for the insert passes. Every triangle's claim and win mark is reset on the way, so the
 * next iteration's claim passes start clean without a fill. One group per tile. */
#include "mesh.glsl"
#include "loop.glsl"
#include "scan.glsl"

layout(local_size_x = 256) in;

void main() {
  bind_buffers();
  uint tile = gl_WorkGroupID.x, lid = gl_LocalInvocationID.x;
  uint n = pass_n();
  uvec2 total;
  uvec2 at = group_exclusive_scan(thread_sums(tile, lid, n), lid, total) +
             uvec2(g_scan.v[2u * tile], g_scan.v[2u * tile + 1u]);
  uint w = loop_get(GDMR_LOOP_WINNERS), nv = loop_get(GDMR_LOOP_NV);
  uint t0 = tile * GDMR_SCAN_TILE + lid * SCAN_PER_THREAD;
  for (uint k = 0u; k < SCAN_PER_THREAD; ++k) {
    uint t = t0 + k;
    if (t >= n) break;
    g_mis_claim.v[t] = 0ul;
    uint a = g_win_at.v[t];
    if (a == 0u) continue;
    g_win_at.v[t] = 0u;
    if (at.x < w) {
      g_winners.v[4u * at.x] = a - 1u;
      g_winners.v[4u * at.x + 1u] = nv + at.x;
      g_winners.v[4u * at.x + 2u] = n + at.y;
      g_winners.v[4u * at.x + 3u] = 0u;
    }
    at += uvec2(1u, g_cands.v[a - 1u].new_triangles);
  }
}
