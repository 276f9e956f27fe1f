// The checker's conformity checks against the input PSLG (CheckOptions::pslg): every input segment in the mesh's
// segment table, every table segment covered by one chain of marked edges, and no triangle in a hole.
#pragma once
#include "check_context.h"

namespace gdmr::checks {

// Every pslg segment is in the mesh's table (by its endpoint pair, either direction), with the pslg's vertex at
// the same id and place.
void check_segment_table(CheckContext& cx);
// Each table segment s is exactly one chain of mesh edges from a to b carrying tri_seg == s, its vertices in
// strictly increasing order along the segment. (That they lie on the segment is checked per edge.)
void check_segments_covered(CheckContext& cx);
// No valid triangle contains a hole point. After check_triangles (reads cx.tri_ok).
void check_holes(CheckContext& cx);

}  // namespace gdmr::checks
