/* gdmr mesh and candidate buffer layout — the ONE definition shared by C++, GLSL and CUDA.
 *
 * Every array here is a flat struct-of-arrays buffer. The host Mesh (mesh.h) holds exactly these arrays in
 * std::vectors, the Vulkan backend holds them in SSBOs and the CUDA backend in device allocations, byte for byte
 * the same, so no backend ever converts between representations.
 *
 * Included from C++ (as a header), from GLSL (#extension GL_GOOGLE_include_directive) and from CUDA. Only the
 * preprocessor and plain 32-bit constants are used so it means the same in all three languages.
 *
 *   points      double2 per vertex                 (x, y)
 *   vert_kind   uint per vertex                    GDMR_VERT_INPUT, GDMR_VERT_FREE, or the input segment id the
 *                                                  (Steiner) vertex was inserted on
 *   tri_v       3 x uint per triangle              vertex ids, counter-clockwise
 *   tri_n       3 x uint per triangle              neighbour across edge i as GDMR_EDGE_REF(t, j) (the twin edge
 *                                                  in the neighbour), or GDMR_NONE on the domain boundary
 *   tri_seg     3 x uint per triangle              input segment id edge i lies on, or GDMR_NONE
 *   tri_region  uint per triangle                  index into the region table, or GDMR_NONE
 *
 * Edge i of triangle t runs from tri_v[3t+i] to tri_v[3t+(i+1)%3]; the vertex opposite it is tri_v[3t+(i+2)%3].
 * Triangles are never deleted: every insertion splits triangles in place and appends the new ones, so the arrays
 * stay dense (no free lists on the GPU).
 */
#ifndef GDMR_LAYOUT_H
#define GDMR_LAYOUT_H

#define GDMR_NONE 0xFFFFFFFFu

/* vert_kind values other than a segment id */
#define GDMR_VERT_INPUT 0xFFFFFFFEu
#define GDMR_VERT_FREE 0xFFFFFFFFu

/* An edge reference packs a triangle and one of its three edges: (t << 2) | i. */
#define GDMR_EDGE_REF(t, i) ((((t)) << 2) | (i))
#define GDMR_EDGE_TRI(r) ((r) >> 2)
#define GDMR_EDGE_IDX(r) ((r) & 3u)
/* Largest triangle count an edge reference can address. */
#define GDMR_MAX_TRIANGLES 0x3FFFFFFFu

/* Candidate kinds: what a refinement candidate wants to insert. */
#define GDMR_CAND_SPLIT_SEGMENT 0u  /* a Steiner point on a subsegment (midpoint or concentric shell) */
#define GDMR_CAND_CIRCUMCENTER 1u   /* the circumcentre of a poor triangle */

/* Where a candidate's point lies in the current mesh. */
#define GDMR_LOC_IN_TRIANGLE 0u  /* strictly inside triangle `where` -> 1-to-3 split */
#define GDMR_LOC_ON_EDGE 1u      /* on edge `where` (an edge reference) -> 2-to-4 split (2-to-2... 1-to-2 on the boundary) */

/* Triangle classification flags (the classify-triangles pass). */
#define GDMR_TRI_OK 0u
#define GDMR_TRI_POOR_ANGLE 1u   /* radius-edge ratio above the bound */
#define GDMR_TRI_POOR_AREA 2u    /* area above the global or regional bound */
#define GDMR_TRI_EXEMPT 4u       /* skinny only because of a small input angle: left alone on purpose */

/* Largest cavity (conflict footprint) a candidate may report; a larger one is truncated and the candidate marked
 * GDMR_FOOTPRINT_OVERFLOW so the selector treats it as conflicting with everything it touches. */
#define GDMR_MAX_FOOTPRINT 64u

#endif /* GDMR_LAYOUT_H */
