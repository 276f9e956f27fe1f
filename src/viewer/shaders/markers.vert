#version 460
#extension GL_GOOGLE_include_directive : require
/* The last iteration's candidates as round markers, one instance each: colour by kind (encroached-subsegment split
 * or circumcentre), winners large and opaque, the candidates that lost the independent-set selection small and
 * faint. Records are struct Marker in mesh_gpu_view.h. */
#include "draw_common.glsl"

struct Marker {
  dvec2 p;
  uint flags;  /* MARKER_* */
  uint pad0, pad1, pad2;
};
#define MARKER_CIRCUMCENTER 1u
#define MARKER_WINNER 2u
layout(buffer_reference, std430, buffer_reference_align = 16) readonly buffer MarkerRef { Marker v[]; };

layout(location = 0) flat out vec4 v_colour;
layout(location = 1) out vec2 v_local;

const vec2 kCorner[6] = vec2[6](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));

void main() {
  const Marker m = MarkerRef(pc.items).v[gl_InstanceIndex];
  const bool winner = (m.flags & MARKER_WINNER) != 0u;
  const vec3 rgb = (m.flags & MARKER_CIRCUMCENTER) != 0u ? vec3(1.0, 0.0, 1.0) : vec3(0.0, 0.9, 1.0);
  const float radius = 0.5 * pc.size_px * (winner ? 1.0 : 0.55);
  v_local = kCorner[gl_VertexIndex];
  gl_Position = vec4(to_clip(m.p) + v_local * radius * pc.px_to_clip, 0.0, 1.0);
  v_colour = vec4(rgb, winner ? 1.0 : 0.55);
}
