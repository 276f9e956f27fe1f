// Checks a PSLG (read from a file or built in memory) before triangulation, repairing what can be repaired
// exactly and refusing the rest. Every decision uses the exact predicates, so the verdict does not depend on
// rounding. Messages name file:line from Pslg::*_lines ("<input>" and the item index for in-memory input);
// docs/INPUT_ERRORS.md lists them all.
//
// Refused (InputError): no vertices; non-finite coordinates (vertices, holes, regions) or region values;
// a segment endpoint out of range; a zero-length segment (both ends the same vertex, or two vertices at the same
// point); fewer than 3 non-collinear distinct vertices; two collinear segments that overlap; with
// ValidateOptions::split_crossings off (--strict-segments), two segments that cross at a point interior to both
// (unless an input vertex sits exactly there: then both are split at it).
//
// Repaired, with a warning (at most a few per kind, then a count):
//  * exact duplicate vertices are REMOVED, and the vertices after them renumbered: segments use the first
//    occurrence, whose marker and attributes are kept. point_markers, point_attrs and point_lines stay in step
//    with points, so every vertex that remains is distinct and used-or-isolated like any other input vertex;
//  * duplicate segments (same endpoints, either order) are dropped, keeping the first;
//  * two segments that cross at a point interior to both (exact orientation tests) are split at the crossing, as
//    Triangle does: the rounded crossing point becomes a new input vertex after the others (marker 0,
//    attributes interpolated along the lower-numbered segment) once it is checked to lie strictly inside the
//    quadrilateral of the four ends (otherwise, for nearly parallel segments, the input is refused); the pieces
//    are checked again (up to 4 rounds) since rounding moved them off the original lines;
//  * a segment with input vertices exactly on its interior (orient2d == 0, strictly between the ends) is
//    replaced, in place, by the chain of pieces between them; each piece keeps the segment's marker and line.
//
// Cost: O(n log n) for the vertex and segment sorting plus a uniform-grid broad phase for the crossing and
// vertex-on-segment tests, linear for inputs of even density.
#pragma once
#include <string>
#include <vector>

#include "../core/pslg.h"

namespace gdmr {

struct ValidateOptions {
  bool split_crossings = true;  // false: refuse crossing segments (--strict-segments)
};

void validate_pslg(Pslg& pslg, std::vector<std::string>& warnings, const ValidateOptions& opt = {});

}  // namespace gdmr
