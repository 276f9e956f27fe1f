#version 460
#extension GL_GOOGLE_include_directive : require
/* Input segments drawn thick: one instance per subsegment edge (a pair of vertex ids from digest.comp), expanded
 * to a quad of pc.size_px pixels in screen space. The quad also extends half a width past both ends (square caps),
 * so consecutive subsegments join without notches. */
#include "draw_common.glsl"

layout(location = 0) flat out vec4 v_colour;

const vec2 kCorner[6] = vec2[6](vec2(0, -1), vec2(1, -1), vec2(1, 1), vec2(0, -1), vec2(1, 1), vec2(0, 1));

void main() {
  const uvec2 e = Uvec2Ref(pc.items).v[gl_InstanceIndex];
  const vec2 a = to_clip(point(e.x)) / pc.px_to_clip, b = to_clip(point(e.y)) / pc.px_to_clip;  /* pixels */
  const float len = length(b - a);
  const vec2 dir = len > 1e-6 ? (b - a) / len : vec2(1, 0);
  const vec2 nrm = vec2(-dir.y, dir.x);
  const vec2 c = kCorner[gl_VertexIndex];
  const float hw = 0.5 * pc.size_px;
  const vec2 p = mix(a, b, c.x) + dir * (2.0 * c.x - 1.0) * hw + nrm * c.y * hw;
  gl_Position = vec4(p * pc.px_to_clip, 0.0, 1.0);
  v_colour = pc.colour;
}
