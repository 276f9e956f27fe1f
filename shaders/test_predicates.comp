/* Test harness for predicates.glsl (tests/test_vk_predicates.cpp, tests/test_vk_context.cpp).
 *
 * Case i reads four points a, b, c, d = points[4 (points_first + i) + 0..3] and writes
 * results[results_first + i]:
 *   bits 0-1   orient2d(a, b, c) + 1        bits 2-3   incircle(a, b, c, d) + 1
 *   bit  4     orient filter failed         bit  5     incircle filter failed
 *   bit  6     orient capacity overflow     bit  7     incircle capacity overflow
 *   bits 8-15  longest expansion, orient    bits 16-23 longest expansion, incircle
 * The *_first offsets let a test put its case anywhere in a big buffer (the context test reads and writes past
 * 128 MiB this way). If `consts` is not null, invocation 0 also writes the filter's error-bound constants there
 * (orient, incircle) so the test can check they equal the host's bit for bit.
 */
#version 450
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_GOOGLE_include_directive : require

#include "layout.h"
#include "predicates.glsl"

layout(local_size_x = 64) in;

layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer Points { dvec2 p[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) writeonly buffer Results { uint r[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) writeonly buffer Consts { double c[]; };

layout(push_constant) uniform Push {
  Points points;
  Results results;
  Consts consts;
  uint points_first;
  uint results_first;
  uint count;
} pc;

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i == 0u && uint64_t(pc.consts) != 0ul) {
    pc.consts.c[0] = GDMR_K_ORIENT_BOUND;
    pc.consts.c[1] = GDMR_K_INCIRCLE_BOUND;
  }
  if (i >= pc.count) return;
  const uint base = 4u * (pc.points_first + i);
  const dvec2 a = pc.points.p[base], b = pc.points.p[base + 1u], c = pc.points.p[base + 2u],
              d = pc.points.p[base + 3u];
  uint oi = 0u, ii = 0u;
  const int o = orient2d_ex(a, b, c, oi);
  const int s = incircle_ex(a, b, c, d, ii);
  uint packed = uint(o + 1) | (uint(s + 1) << 2);
  packed |= (oi & GDMR_PRED_FILTER_FAILED) != 0u ? (1u << 4) : 0u;
  packed |= (ii & GDMR_PRED_FILTER_FAILED) != 0u ? (1u << 5) : 0u;
  packed |= (oi & GDMR_PRED_CAPACITY) != 0u ? (1u << 6) : 0u;
  packed |= (ii & GDMR_PRED_CAPACITY) != 0u ? (1u << 7) : 0u;
  packed |= ((oi >> GDMR_PRED_LEN_SHIFT) & 0xFFu) << 8;
  packed |= ((ii >> GDMR_PRED_LEN_SHIFT) & 0xFFu) << 16;
  pc.results.r[pc.results_first + i] = packed;
}
