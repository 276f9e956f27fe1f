#version 460
#extension GL_GOOGLE_include_directive : require
/* Slot allocation, pass 2 (scan.glsl), one workgroup: the tile sums become exclusive offsets; then the totals are
 * held against the Steiner cap (the first `room` winners in triangle order stay, as the driver truncates its
 * ordered list) and against the capacities the host guaranteed for the batch. A winner set that does not fit
 * stops the batch before anything is inserted (GDMR_HALT_GROW with what it needs); the host grows the buffers
 * and runs the iteration again. */
#include "mesh.glsl"
#include "loop.glsl"
#include "scan.glsl"

layout(local_size_x = 256) in;

void main() {
  bind_buffers();
  if (loop_halted()) return;
  uint lid = gl_LocalInvocationID.x;
  uint nt = loop_get(GDMR_LOOP_NT);
  uint tiles = (nt + GDMR_SCAN_TILE - 1u) / GDMR_SCAN_TILE;
  uvec2 carry = uvec2(0u);
  for (uint base = 0u; base < tiles; base += SCAN_GROUP) {
    uint tile = base + lid;
    uvec2 v = tile < tiles ? uvec2(at_u(g_scan, 2u * tile).v[0], at_u(g_scan, 2u * tile + 1u).v[0]) : uvec2(0u);
    uvec2 total;
    uvec2 off = group_exclusive_scan(v, lid, total) + carry;
    if (tile < tiles) {
      at_u(g_scan, 2u * tile).v[0] = off.x;
      at_u(g_scan, 2u * tile + 1u).v[0] = off.y;
    }
    carry += total;
  }
  if (lid != 0u) return;
  uint room = loop_get(GDMR_LOOP_ROOM);
  uint w = min(carry.x, room);
  uint nv = loop_get(GDMR_LOOP_NV);
  /* Upper bounds even under the cap (all winners' triangles): the check never under-reserves. */
  uint need_tris = nt + carry.y, need_verts = nv + w;
  loop_set(GDMR_LOOP_NEED_TRIS, need_tris);
  loop_set(GDMR_LOOP_NEED_VERTS, need_verts);
  loop_set(GDMR_LOOP_NEED_WINNERS, w);
  if (need_tris > loop_get(GDMR_LOOP_CAP_TRIS) || need_verts > loop_get(GDMR_LOOP_CAP_VERTS) ||
      w > loop_get(GDMR_LOOP_CAP_WINNERS) || 6u * w > loop_get(GDMR_LOOP_CAP_WORK) || need_tris > GDMR_MAX_TRIANGLES) {
    halt(GDMR_HALT_GROW);
    return;
  }
  loop_set(GDMR_LOOP_WINNERS, w);
  loop_set(GDMR_LOOP_CAPPED, carry.x > room ? 1u : 0u);
}
