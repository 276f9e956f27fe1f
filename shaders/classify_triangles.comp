#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 2: a candidate for every poor triangle: its Steiner point (rules_math.h steiner_point: the off-centre, or
 * the circumcentre) located by a walk, with its cavity as footprint; or, when the point lies beyond or on a
 * subsegment, or encroaches one, that subsegment's split instead.
 * One invocation per triangle. The census is census.comp. */
#include "mesh.glsl"
#include "predicates.glsl"
#include "rules_math.h"
#include "segment_rules.glsl"
#include "triangle_status.glsl"
#include "locate.glsl"
#include "cavity.glsl"
#include "star_search.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint t = gl_GlobalInvocationID.x;
  if (t >= pass_n()) return;
  TriStatus s = triangle_status(t);
  if (s.status != TRI_POOR) return;
  /* A poor triangle too small for its coordinates gets no candidate (rules_math.h below_resolution). */
  if (below_resolution(P(tv(t, 0u)), P(tv(t, 1u)), P(tv(t, 2u)), s.sh)) return;
  dvec2 cc = steiner_point(P(tv(t, 0u)), P(tv(t, 1u)), P(tv(t, 2u)), pc.off_constant);
  if ((pc.flags & GDMR_PF_STAR_SEARCH) != 0u && s.bad_angle && !s.bad_area) cc = star_search(t, cc, s.sh);
  bool graded = (pc.flags & GDMR_PF_GRADED) != 0u;
  double priority = triangle_priority(graded, s.bad_angle, s.bad_area, s.re2, pc.ratio_bound2, s.sh, s.amax);
  uint where_;
  uint kind = locate_from(t, cc, where_);
  if (kind == LOC_LOST || kind == LOC_ON_VERTEX) return;
  if (kind == LOC_BLOCKED || (kind == LOC_ON_EDGE && e_seg(where_) != GDMR_NONE)) {
    /* The point lies beyond (or on) a subsegment: split that instead. */
    atomicAdd(at_u(g_counters, GDMR_CNT_REJECTED).v[0], 1u);
    emit_split(where_);
    return;
  }
  /* The point of a triangle that is too large is held to the diametral circle, not the lens: area refinement
   * fills the domain with points, and lens-allowed ones next to subsegments that are split later leave skinny
   * triangles there that feed on themselves at high angle bounds (Triangle deletes such points; we do not). */
  double lens = s.bad_area ? 0.0LF : pc.lens;
  uint loc;
  if (kind == LOC_ON_EDGE) {
    loc = GDMR_LOC_ON_EDGE;
    grow_cavity(cc, e_tri(where_), e_tri(e_twin(where_)), lens);
  } else {
    loc = GDMR_LOC_IN_TRIANGLE;
    grow_cavity(cc, where_, GDMR_NONE, lens);
  }
  if (g_encroached != GDMR_NONE) {
    atomicAdd(at_u(g_counters, GDMR_CNT_REJECTED).v[0], 1u);
    emit_split(g_encroached);
    return;
  }
  if (graded) add_rings(GDMR_GRADED_RINGS);
  emit_candidate(cc, priority, GDMR_CAND_CIRCUMCENTER, loc, where_, t, GDMR_NONE);
}
