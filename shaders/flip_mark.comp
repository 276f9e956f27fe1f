#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 4a: for every queued edge, test the Delaunay condition (exact incircle) and, if it must flip, claim both
 * its triangles with (epoch << 32) | ~key through atomicMax: each triangle ends up held by the smallest-keyed
 * flippable edge touching it this round, so the winners (pass 4b) never share a triangle (the paper's flip MIS)
 * and the outcome does not depend on thread order. One invocation per work entry. */
#include "mesh.glsl"
#include "predicates.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint k = gl_GlobalInvocationID.x;
  if (k >= pass_n()) return;
  uint e = at_u(g_work_in, k).v[0];
  uint flag = GDMR_NONE;
  uint tw = e_twin(e);
  if (tw != GDMR_NONE && e_seg(e) == GDMR_NONE &&
      incircle(P(e_org(e)), P(e_dst(e)), P(e_apex(e)), P(e_apex(tw))) > 0) {
    uint key = min(e, tw);
    uint64_t claim = (uint64_t(pc.epoch) << 32) | uint64_t(~key);
    atomicMax(at_u64(g_flip_claim, e_tri(e)).v[0], claim);
    atomicMax(at_u64(g_flip_claim, e_tri(tw)).v[0], claim);
    atomicAdd(at_u(g_counters, GDMR_CNT_FLIPPABLE).v[0], 1u);
    flag = key;
  }
  at_u(g_work_flag, k).v[0] = flag;
}
