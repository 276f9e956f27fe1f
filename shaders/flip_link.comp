#version 460
#extension GL_GOOGLE_include_directive : require
/* Pass 4c: links the four outer edges of every flipped pair and queues them for the next flip round. */
#include "mesh.glsl"
#include "topology.glsl"

layout(local_size_x = 128) in;

void main() {
  bind_buffers();
  uint k = gl_GlobalInvocationID.x;
  if (k >= pass_n()) return;
  uint t = at_u(g_work_flag, k).v[0];
  if (t == GDMR_NONE) return;
  uint u = e_tri(at_u(g_tri_n, 3u * t + 2u).v[0]);
  uint outer[4] = uint[4](GDMR_EDGE_REF(t, 0u), GDMR_EDGE_REF(t, 1u), GDMR_EDGE_REF(u, 0u), GDMR_EDGE_REF(u, 1u));
  for (uint m = 0u; m < 4u; ++m) {
    link_outer_edge(outer[m]);
    work_push(outer[m]);
  }
}
