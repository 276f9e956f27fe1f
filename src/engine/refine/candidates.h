// Refinement candidates: points some pass wants to insert, each with its conflict footprint (the triangles its
// insertion would rebuild). Passes produce them; the selector (mis.h) picks a conflict-free subset.
#pragma once
#include <cstdint>
#include <vector>

#include "../core/layout.h"
#include "../core/pslg.h"

namespace gdmr {

// Laid out exactly as the GPU's candidate records (struct GpuCandidate in shaders/mesh.glsl, std430: 56 bytes), so
// a GPU backend downloads candidates straight into this vector.
struct Candidate {
  Vec2 point;                   // where the new vertex goes
  double priority = 0;          // larger goes first (within a kind)
  uint32_t kind = 0;            // GDMR_CAND_*
  uint32_t loc = 0;             // GDMR_LOC_*
  uint32_t where = GDMR_NONE;   // triangle id (LOC_IN_TRIANGLE) or edge reference (LOC_ON_EDGE)
  uint32_t source = GDMR_NONE;  // the poor triangle, or the subsegment's edge reference: unique within a kind
  uint32_t segment = GDMR_NONE; // the input segment a split point lies on
  uint32_t fp_begin = 0, fp_count = 0;  // footprint triangles: footprint[fp_begin .. fp_begin + fp_count)
  uint32_t new_triangles = 0;   // triangles the insertion appends: 2 inside a triangle or on an interior edge, 1 on the boundary
};
static_assert(sizeof(Candidate) == 56, "Candidate must match the GPU record");

struct CandidateSet {
  std::vector<Candidate> cands;
  std::vector<uint32_t> footprint;
  void clear() {
    cands.clear();
    footprint.clear();
  }
};

}  // namespace gdmr
