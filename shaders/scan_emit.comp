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
             uvec2(at_u(g_scan, 2u * tile).v[0], at_u(g_scan, 2u * tile + 1u).v[0]);
  uint w = loop_get(GDMR_LOOP_WINNERS), nv = loop_get(GDMR_LOOP_NV);
  uint t0 = tile * GDMR_SCAN_TILE + lid * SCAN_PER_THREAD;
  for (uint k = 0u; k < SCAN_PER_THREAD; ++k) {
    uint t = t0 + k;
    if (t >= n) break;
    at_u64(g_mis_claim, t).v[0] = 0ul;
    uint a = at_u(g_win_at, t).v[0];
    if (a == 0u) continue;
    at_u(g_win_at, t).v[0] = 0u;
    if (at.x < w) {
      at_u(g_winners, 4u * at.x).v[0] = a - 1u;
      at_u(g_winners, 4u * at.x + 1u).v[0] = nv + at.x;
      at_u(g_winners, 4u * at.x + 2u).v[0] = n + at.y;
      at_u(g_winners, 4u * at.x + 3u).v[0] = 0u;
    }
    at += uvec2(1u, at_c(g_cands, a - 1u).v[0].new_triangles);
  }
}
