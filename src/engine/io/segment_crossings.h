// Two input segments that cross at a point interior to both are split there, as Triangle does: the crossing
// point becomes a new input vertex on both (io/pslg_validate.cpp finds the pairs with exact orientation tests;
// these are the geometric pieces).
#pragma once
#include <cstdint>

#include "../core/pslg.h"

namespace gdmr {

// The crossing point of segments (a, b) and (c, d), which cross at a point interior to both, rounded to doubles.
// Returns false when the rounded point does not lie strictly inside the quadrilateral a, c, b, d (exact test):
// only then do the four pieces from it to the ends meet nothing but each other at it, whatever the rounding did.
// (For nearly parallel segments the rounded point can fall outside; such input is refused.)
bool crossing_point(Vec2 a, Vec2 b, Vec2 c, Vec2 d, Vec2& p);

// Appends p to the PSLG as an input vertex lying on segment s: marker 0 (the boundary-marker rules give it its
// segments' markers), attributes interpolated linearly along s (Triangle interpolates along the segment it
// inserts), provenance the segment's line. Returns its id.
uint32_t add_crossing_vertex(Pslg& pslg, uint32_t s, Vec2 p);

}  // namespace gdmr
