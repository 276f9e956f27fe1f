/* Slot allocation of the resident loop: the device-MIS winners, listed in the order of their footprints' first
 * triangles (mis_check marks win_at[t] = candidate + 1), each with its new vertex and first new triangle: the
 * order ClaimMis::order_winners gives the serial reference (refine/mis.cpp). A three-pass scan over the
 * triangles: scan_reduce sums each tile of GDMR_SCAN_TILE triangles, scan_tiles turns the tile sums into offsets
 * (one workgroup), scan_emit writes the records. 256 invocations per group, 8 consecutive triangles each. */
#define SCAN_GROUP 256u
#define SCAN_PER_THREAD 8u

shared uvec2 s_scan[SCAN_GROUP];

/* Winners (x) and triangles they append (y) among this invocation's triangles of tile `tile`. */
uvec2 thread_sums(uint tile, uint lid, uint n) {
  uvec2 sum = uvec2(0u);
  uint t0 = tile * GDMR_SCAN_TILE + lid * SCAN_PER_THREAD;
  for (uint k = 0u; k < SCAN_PER_THREAD; ++k) {
    uint t = t0 + k;
    if (t >= n) break;
    uint a = at_u(g_win_at, t).v[0];
    if (a != 0u) sum += uvec2(1u, at_c(g_cands, a - 1u).v[0].new_triangles);
  }
  return sum;
}

/* Exclusive prefix sums of `v` over the group (Hillis-Steele in shared memory); `total` gets the group's sum.
 * Every invocation of the group must call it. */
uvec2 group_exclusive_scan(uvec2 v, uint lid, out uvec2 total) {
  s_scan[lid] = v;
  barrier();
  for (uint off = 1u; off < SCAN_GROUP; off <<= 1u) {
    uvec2 add = lid >= off ? s_scan[lid - off] : uvec2(0u);
    barrier();
    s_scan[lid] += add;
    barrier();
  }
  total = s_scan[SCAN_GROUP - 1u];
  uvec2 inclusive = s_scan[lid];
  barrier();
  return inclusive - v;
}
