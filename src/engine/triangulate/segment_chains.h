// Joins the subsegments of an existing mesh back into straight segments (for refining it, existing_mesh.h).
// A mesh written after refinement lists each segment as the chain of subsegments its Steiner points cut it
// into; refinement rules (concentric shells, the small-angle exemption) need to know which vertices are segment
// ends (input vertices) and which are Steiner points on a segment, so the chains are recovered here.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "../core/no_init_allocator.h"
#include "../core/pslg.h"

namespace gdmr {

struct Subsegment {
  uint32_t a = 0, b = 0;
  int marker = 0;
  SourceLine line;  // where it was listed (the .poly), or the .ele for a boundary edge
};

struct JoinedSegments {
  std::vector<Segment> segments;
  std::vector<SourceLine> lines;     // per segment: the line of its first listed subsegment
  std::vector<uint32_t> segment_of;  // per subsegment: the segment it is part of
  MeshArray<uint32_t> vert_kind;     // per vertex: GDMR_VERT_INPUT (a segment end), a segment id (a vertex
                                     // inside that segment) or GDMR_VERT_FREE (on no subsegment): the
                                     // mesh's own array, moved into it
};

// A vertex continues a segment when exactly two subsegments meet there, with the same marker, and it lies on
// the straight line between their far ends (within half the checker's tolerance, check/checker.h, so that every
// joined segment passes its "lies on" test). A chain whose vertices drift off the line between its ends (a
// gently curving polyline) is cut at the vertex farthest off, again until every piece is straight; a closed
// loop of such vertices is cut at its first vertex and its farthest one.
JoinedSegments join_subsegments(std::span<const Vec2> points, const std::vector<Subsegment>& subs);

}  // namespace gdmr
