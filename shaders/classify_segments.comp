#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 1: every subsegment whose diametral circle strictly holds the apex of an adjacent triangle becomes a split
 * candidate (midpoint or concentric-shell point) with its cavity as footprint. One invocation per triangle;
 * each subsegment is examined once, from its canonical side. */
#include "mesh.glsl"
#include "predicates.glsl"
#include "rules_math.h"
#include "segment_rules.glsl"
#include "cavity.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint t = gl_GlobalInvocationID.x;
  if (t >= pass_n()) return;
  for (uint i = 0u; i < 3u; ++i) {
    uint e = GDMR_EDGE_REF(t, i);
    if (e_seg(e) == GDMR_NONE) continue;
    uint tw = e_twin(e);
    if (tw != GDMR_NONE && tw < e) continue;
    dvec2 a = P(e_org(e)), b = P(e_dst(e));
    bool hit = encroaches(a, b, P(e_apex(e)), pc.lens) || (tw != GDMR_NONE && encroaches(a, b, P(e_apex(tw)), pc.lens));
    if (hit) emit_split(e);
  }
}
