#version 460
#extension GL_GOOGLE_include_directive : require
/* Slot allocation, pass 1 (scan.glsl): the winners and new triangles of each tile. One group per tile. */
#include "mesh.glsl"
#include "scan.glsl"

layout(local_size_x = 256) in;

void main() {
  bind_buffers();
  uint tile = gl_WorkGroupID.x, lid = gl_LocalInvocationID.x;
  uvec2 total;
  group_exclusive_scan(thread_sums(tile, lid, pass_n()), lid, total);
  if (lid == 0u) {
    at_u(g_scan, 2u * tile).v[0] = total.x;
    at_u(g_scan, 2u * tile + 1u).v[0] = total.y;
  }
}
