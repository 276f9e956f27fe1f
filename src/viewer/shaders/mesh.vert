#version 460
#extension GL_GOOGLE_include_directive : require
/* Triangles without a vertex or index buffer: vertex k of the draw is corner k % 3 of triangle k / 3, fetched from
 * the engine's tri_v and points arrays. Fill mode colours each triangle by its smallest angle (flat). */
#include "draw_common.glsl"

layout(location = 0) flat out vec4 v_colour;

void main() {
  const uint k = uint(gl_VertexIndex);
  gl_Position = vec4(to_clip(point(UintRef(pc.tri_v).v[k])), 0.0, 1.0);
  if (pc.mode == DRAW_MODE_FILL)
    v_colour = vec4(angle_colour(FloatRef(pc.tri_angle).v[k / 3u]), 1.0);
  else
    v_colour = pc.colour;
}
