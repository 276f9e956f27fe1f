#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 2: a candidate for every poor triangle: its circumcentre located by a walk, with its cavity as footprint;
 * or, when the circumcentre lies beyond or on a subsegment, or encroaches one, that subsegment's split instead.
 * One invocation per triangle. The census is census.comp. */
#include "mesh.glsl"
#include "predicates.glsl"
#include "geometry.glsl"
#include "segment_rules.glsl"
#include "triangle_status.glsl"
#include "locate.glsl"
#include "cavity.glsl"

layout(local_size_x = 128) in;

/* A poor triangle too small for its coordinates gets no candidate: below_resolution in refine/segment_rules.h,
 * operation for operation. */
bool below_resolution(dvec2 a, dvec2 b, dvec2 c, Shape sh) {
  double mag = max(max(max(abs(a.x), abs(a.y)), max(abs(b.x), abs(b.y))), max(abs(c.x), abs(c.y)));
  precise double limit = mag * 5.684341886080802e-14LF; /* 2^-44, exactly */
  precise double limit2 = limit * limit;
  return min(min(sh.l0, sh.l1), sh.l2) < limit2;
}

void main() {
  bind_buffers();
  uint t = gl_GlobalInvocationID.x;
  if (t >= pass_n()) return;
  TriStatus s = triangle_status(t);
  if (s.status != TRI_POOR) return;
  if (below_resolution(P(tv(t, 0u)), P(tv(t, 1u)), P(tv(t, 2u)), s.sh)) return;
  dvec2 cc = circumcenter(P(tv(t, 0u)), P(tv(t, 1u)), P(tv(t, 2u)));
  double priority = max(s.bad_angle ? s.re2 / pc.ratio_bound2 : 0.0LF, s.bad_area ? s.sh.area / s.amax : 0.0LF);
  uint where_;
  uint kind = locate_from(t, cc, where_);
  if (kind == LOC_LOST || kind == LOC_ON_VERTEX) return;
  if (kind == LOC_BLOCKED || (kind == LOC_ON_EDGE && e_seg(where_) != GDMR_NONE)) {
    /* The circumcentre lies beyond (or on) a subsegment: split that instead. */
    atomicAdd(g_counters.v[GDMR_CNT_REJECTED], 1u);
    emit_split(where_);
    return;
  }
  uint loc;
  if (kind == LOC_ON_EDGE) {
    loc = GDMR_LOC_ON_EDGE;
    grow_cavity(cc, e_tri(where_), e_tri(e_twin(where_)));
  } else {
    loc = GDMR_LOC_IN_TRIANGLE;
    grow_cavity(cc, where_, GDMR_NONE);
  }
  if (g_encroached != GDMR_NONE) {
    atomicAdd(g_counters.v[GDMR_CNT_REJECTED], 1u);
    emit_split(g_encroached);
    return;
  }
  emit_candidate(cc, priority, GDMR_CAND_CIRCUMCENTER, loc, where_, t, GDMR_NONE);
}
