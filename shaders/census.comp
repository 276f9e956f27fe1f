#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
/* The triangle census: poor (of them too large) and exempt counts, the worst radius-edge ratio and the quality sum (fixed point, so
 * the total does not depend on summation order). Kept apart from classify_triangles so that shader stays free of
 * subgroup operations (llvmpipe compiles large shaders with subgroup operations very slowly). */
#include "mesh.glsl"
#include "rules_math.h"
#include "segment_rules.glsl"
#include "triangle_status.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint t = gl_GlobalInvocationID.x;
  uint qfixed = 0u, poor = 0u, exempt = 0u, poor_area = 0u;
  if (t < pass_n()) {
    TriStatus s = triangle_status(t);
    qfixed = uint(max(quality(s.sh), 0.0LF) * GDMR_QUALITY_SCALE);
    if (s.status == TRI_POOR) {
      poor = 1u;
      poor_area = s.bad_area ? 1u : 0u;
      atomicMax(at_u(g_counters, GDMR_CNT_WORST_RATIO).v[0], floatBitsToUint(float(sqrt(s.re2))));
    }
    if (s.status == TRI_EXEMPT) exempt = 1u;
  }
  uint qsum = subgroupAdd(qfixed), npoor = subgroupAdd(poor), nexempt = subgroupAdd(exempt);
  uint narea = subgroupAdd(poor_area);
  if (subgroupElect()) {
    atomicAdd(at_u64(g_counters64, GDMR_CNT_QSUM_LO / 2u).v[0], uint64_t(qsum));
    if (npoor != 0u) atomicAdd(at_u(g_counters, GDMR_CNT_POOR).v[0], npoor);
    if (nexempt != 0u) atomicAdd(at_u(g_counters, GDMR_CNT_EXEMPT).v[0], nexempt);
    if (narea != 0u) atomicAdd(at_u(g_counters, GDMR_CNT_POOR_AREA).v[0], narea);
  }
}
