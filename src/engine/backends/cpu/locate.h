// Point location and cavity search on the host mesh: the reference for the GPU locate and footprint passes.
#pragma once
#include <cstdint>
#include <vector>

#include "../../core/mesh.h"

namespace gdmr {

struct Location {
  enum Kind { kInTriangle, kOnEdge, kOnVertex, kBlocked, kLost } kind = kLost;
  uint32_t where = GDMR_NONE;  // triangle (kInTriangle), edge reference (kOnEdge, kBlocked: the segment edge hit)
};

// Walks along the straight line from the centroid of `start` towards p, never crossing a segment or the domain
// boundary: kBlocked names the subsegment edge the line hits first.
Location locate_from(const Mesh& m, uint32_t start, Vec2 p);

// The Bowyer-Watson cavity of p: triangles whose circumcircle strictly contains p, grown from `seeds` without
// crossing subsegments, appended to `out`, at most GDMR_MAX_FOOTPRINT of them (as on the GPU; layout.h says why
// that is safe). Subsegments on the cavity's boundary that p encroaches upon
// (rules_math.h encroaches with `lens`) are appended to `encroached` as edge references. `stamp`/`round` mark
// visited triangles.
// `bound` replaces GDMR_MAX_FOOTPRINT where given (the star search's GDMR_STAR_MAX_CAVITY + 1).
void cavity(const Mesh& m, Vec2 p, const uint32_t* seeds, int num_seeds, std::vector<uint32_t>& out,
            std::vector<uint32_t>& encroached, std::vector<uint32_t>& stamp, uint32_t round, double lens,
            uint32_t bound = GDMR_MAX_FOOTPRINT);

// The graded order's spacing (GDMR_GRADED_RINGS in core/layout.h): appends `rings` rings of neighbouring triangles
// to the footprint out[begin ..), breadth-first in the GPU passes' order, until the footprint holds
// GDMR_MAX_FOOTPRINT triangles. `stamp`/`round` are the cavity's (its triangles are marked).
void add_rings(const Mesh& m, uint32_t rings, size_t begin, std::vector<uint32_t>& out, std::vector<uint32_t>& stamp,
               uint32_t round);

}  // namespace gdmr
