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
  uint e = g_work_in.v[k];
  uint flag = GDMR_NONE;
  uint tw = e_twin(e);
  if (tw != GDMR_NONE && e_seg(e) == GDMR_NONE &&
      incircle(P(e_org(e)), P(e_dst(e)), P(e_apex(e)), P(e_apex(tw))) > 0) {
    uint key = min(e, tw);
    uint64_t claim = (uint64_t(pc.epoch) << 32) | uint64_t(~key);
    atomicMax(g_flip_claim.v[e_tri(e)], claim);
    atomicMax(g_flip_claim.v[e_tri(tw)], claim);
    atomicAdd(g_counters.v[GDMR_CNT_FLIPPABLE], 1u);
    flag = key;
  }
  g_work_flag.v[k] = flag;
}
