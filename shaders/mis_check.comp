#version 460
/* Device-side MIS, pass 2: a candidate that holds every triangle of its footprint wins. Winners' footprints are
 * disjoint: each triangle has one holder. Driven by the host, a winner is appended to the winners list (the host
 * puts it in order before allocating slots). In the resident loop it marks its footprint's first triangle instead
 * (win_at = candidate + 1), and the scan passes list the winners in triangle order, the order the serial
 * reference allocates slots in, so the mesh never depends on the order of these invocations. */
#include "mesh.glsl"
#include "mis.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint i = gl_GlobalInvocationID.x;
  if (i >= pass_n()) return;
  GpuCandidate c = at_c(g_cands, i).v[0];
  if (c.fp_count == 0u) return;  /* cannot be ordered (no classify pass emits one) */
  uint64_t key = claim_key(c);
  for (uint k = 0u; k < c.fp_count; ++k)
    if (at_u64(g_mis_claim, at_u(g_footprint, c.fp_begin + k).v[0]).v[0] != key) return;
  uint w = atomicAdd(at_u(g_counters, GDMR_CNT_MIS_WINNERS).v[0], 1u);
  if ((pc.flags & GDMR_PF_RESIDENT) != 0u) at_u(g_win_at, at_u(g_footprint, c.fp_begin).v[0]).v[0] = i + 1u;
  else at_u(g_winners, w).v[0] = i;
}
