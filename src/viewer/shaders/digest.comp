#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
/* What the viewer derives from the mesh once per refinement step, on the GPU, so that no frame ever walks millions
 * of triangles on the host:
 *   tri_angle[t]  the smallest angle of triangle t in degrees (the fill colour)
 *   edges[]       every triangle edge that lies on an input segment, as a vertex pair (drawn thick); an interior
 *                 subsegment appears once from each side, which draws the same pixels twice and needs no tri_n
 *   stats         a VkDrawIndirectCommand whose instanceCount is the edge count (the segment draw reads it in
 *                 place), the smallest angle overall, and a histogram of smallest angles in 1-degree bins
 *   partials[g]   sum of the quality 4 sqrt(3) A / (l0^2 + l1^2 + l2^2) over work group g (summed on the host in
 *                 double: a float atomic sum would depend on the order of additions)
 * Mirrored by struct DigestParams / DigestStatsWords in mesh_gpu_view.cpp. */
#include "layout.h"

layout(local_size_x = 256) in;

layout(push_constant) uniform DigestParams {
  uint64_t points, tri_v, tri_seg;
  uint64_t tri_angle, edges, stats, partials;
  uint num_triangles;
  uint edge_capacity;
  uint base;  /* first triangle of this dispatch (large meshes are dispatched in chunks) */
  uint pad;
} dp;

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer Dvec2Ref { dvec2 v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) readonly buffer UintRef { uint v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer FloatOut { float v[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer Uvec2Out { uvec2 v[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer StatsOut { uint v[]; };

#define STAT_EDGE_COUNT 1u  /* VkDrawIndirectCommand::instanceCount */
#define STAT_MIN_ANGLE 4u   /* float bits; non-negative floats order like their bits */
#define STAT_HIST 8u        /* 60 bins */
#define NUM_BINS 60u

shared uint s_hist[NUM_BINS];
shared float s_sum[256];

void main() {
  const uint lid = gl_LocalInvocationID.x;
  const uint t = dp.base + gl_GlobalInvocationID.x;
  if (lid < NUM_BINS) s_hist[lid] = 0u;
  barrier();

  float q = 0.0;
  if (t < dp.num_triangles) {
    UintRef tv = UintRef(dp.tri_v);
    Dvec2Ref pts = Dvec2Ref(dp.points);
    const uint v0 = tv.v[3u * t], v1 = tv.v[3u * t + 1u], v2 = tv.v[3u * t + 2u];
    const dvec2 a = pts.v[v0], b = pts.v[v1], c = pts.v[v2];
    const dvec2 ab = b - a, bc = c - b, ca = a - c;
    const double l0 = dot(ab, ab), l1 = dot(bc, bc), l2 = dot(ca, ca);
    const double cross2 = abs(ab.x * (c.y - a.y) - ab.y * (c.x - a.x));  /* twice the area */
    /* The smallest angle lies opposite the shortest edge, between the two longer ones: sin = 2A / (lb * lc).
     * asin is well conditioned there (the angle is at most 60 degrees), and the ratio is formed in double. */
    const double lmin = min(l0, min(l1, l2));
    const double lb_lc = (l0 + l1 + l2 - lmin) == 0.0 ? 0.0 : sqrt(l0 * l1 * l2 / max(lmin, 1e-300));
    const double s = lb_lc > 0.0 ? cross2 / lb_lc : 0.0;
    const float deg = degrees(asin(clamp(float(s), 0.0, 1.0)));
    FloatOut(dp.tri_angle).v[t] = deg;
    const double lsum = l0 + l1 + l2;
    q = lsum > 0.0 ? float(2.0 * 1.7320508075688772 * cross2 / lsum) : 0.0;
    atomicAdd(s_hist[min(uint(deg), NUM_BINS - 1u)], 1u);
    atomicMin(StatsOut(dp.stats).v[STAT_MIN_ANGLE], floatBitsToUint(deg));

    UintRef seg = UintRef(dp.tri_seg);
    const uint vs[3] = uint[3](v0, v1, v2);
    for (uint i = 0u; i < 3u; ++i) {
      if (seg.v[3u * t + i] == GDMR_NONE) continue;
      const uint slot = atomicAdd(StatsOut(dp.stats).v[STAT_EDGE_COUNT], 1u);
      if (slot < dp.edge_capacity) Uvec2Out(dp.edges).v[slot] = uvec2(vs[i], vs[(i + 1u) % 3u]);
    }
  }

  s_sum[lid] = q;
  barrier();
  for (uint w = 128u; w > 0u; w >>= 1u) {
    if (lid < w) s_sum[lid] += s_sum[lid + w];
    barrier();
  }
  if (lid == 0u) FloatOut(dp.partials).v[t / 256u] = s_sum[0];
  if (lid < NUM_BINS && s_hist[lid] != 0u) atomicAdd(StatsOut(dp.stats).v[STAT_HIST + lid], s_hist[lid]);
}
