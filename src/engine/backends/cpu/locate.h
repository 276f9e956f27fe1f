// Point location and cavity search on the host mesh: the reference for the GPU locate and footprint passes.
#pragma once
#include <cstdint>
#include <vector>

#include "core/mesh.h"

namespace gdmr {

struct Location {
  enum Kind { kInTriangle, kOnEdge, kOnVertex, kBlocked, kLost } kind = kLost;
  uint32_t where = GDMR_NONE;  // triangle (kInTriangle), edge reference (kOnEdge, kBlocked: the segment edge hit)
};

// Walks along the straight line from the centroid of `start` towards p, never crossing a segment or the domain
// boundary: kBlocked names the subsegment edge the line hits first.
Location locate_from(const Mesh& m, uint32_t start, Vec2 p);

// The Bowyer-Watson cavity of p: triangles whose circumcircle strictly contains p, grown from `seeds` without
// crossing subsegments, appended to `out`. Subsegments on the cavity's boundary whose diametral circle strictly
// contains p (p encroaches them) are appended to `encroached` as edge references. `stamp`/`round` mark visited
// triangles.
void cavity(const Mesh& m, Vec2 p, const uint32_t* seeds, int num_seeds, std::vector<uint32_t>& out,
            std::vector<uint32_t>& encroached, std::vector<uint32_t>& stamp, uint32_t round);

// Is p strictly inside the diametral circle of the subsegment (a, b)?
bool encroaches(Vec2 a, Vec2 b, Vec2 p);

}  // namespace gdmr
