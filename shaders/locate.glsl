/* Point location: the straight walk of src/engine/backends/cpu/locate.cpp, decision for decision. */

#define LOC_IN_TRIANGLE 0u
#define LOC_ON_EDGE 1u
#define LOC_ON_VERTEX 2u
#define LOC_BLOCKED 3u
#define LOC_LOST 4u

/* Walks from the centroid of `start` towards p without crossing a subsegment or the boundary.
 * Returns the LOC_* kind; `where` is the triangle, or the edge reference (on an edge / the subsegment hit). */
uint locate_from(uint start, dvec2 p, out uint where) {
  dvec2 q = (P(tv(start, 0u)) + P(tv(start, 1u)) + P(tv(start, 2u))) * (1.0LF / 3.0LF);
  uint t = start;
  for (uint step = 0u; step < GDMR_WALK_LIMIT; ++step) {
    int beyond0 = -1, beyond1 = -1, zero = -1, nzero = 0, nbeyond = 0;
    for (uint i = 0u; i < 3u; ++i) {
      int o = orient2d(P(tv(t, i)), P(tv(t, (i + 1u) % 3u)), p);
      if (o < 0) {
        if (nbeyond == 0) beyond0 = int(i); else beyond1 = int(i);
        ++nbeyond;
      } else if (o == 0) {
        zero = int(i);
        ++nzero;
      }
    }
    if (nbeyond == 0) {
      if (nzero == 0) { where = t; return LOC_IN_TRIANGLE; }
      if (nzero == 1) { where = GDMR_EDGE_REF(t, uint(zero)); return LOC_ON_EDGE; }
      where = t;
      return LOC_ON_VERTEX;
    }
    int exit_edge = beyond0;
    for (int k = 0; k < nbeyond; ++k) {
      uint i = uint(k == 0 ? beyond0 : beyond1);
      if (orient2d(q, p, P(tv(t, i))) <= 0 && orient2d(q, p, P(tv(t, (i + 1u) % 3u))) >= 0) {
        exit_edge = int(i);
        break;
      }
    }
    uint e = GDMR_EDGE_REF(t, uint(exit_edge));
    if (e_seg(e) != GDMR_NONE || e_twin(e) == GDMR_NONE) { where = e; return LOC_BLOCKED; }
    t = e_tri(e_twin(e));
  }
  where = GDMR_NONE;
  return LOC_LOST;
}
