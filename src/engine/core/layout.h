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

/* Per-segment endpoint flags (refine/segment_rules.h): endpoint a / b meets another segment at a small angle
 * (the triangle exemption), or meets another segment at all (concentric-shell splits). */
#define GDMR_SEG_SMALL_A 1u
#define GDMR_SEG_SMALL_B 2u
#define GDMR_SEG_SHARED_A 4u
#define GDMR_SEG_SHARED_B 8u

/* Largest cavity (conflict footprint) a GPU candidate reports; a larger one is truncated. That is safe: the located
 * triangle(s) always come first, so two winners never split the same triangle, and the flips that follow restore
 * the Delaunay property whatever the cavities were. */
#define GDMR_MAX_FOOTPRINT 64u

/* ---- GPU backends: the buffer table ------------------------------------------------------------------------
 * Every GPU buffer is reached through its device address; a small table buffer holds the addresses at these
 * indices (uint64 each), so passes need one push-constant address and buffers can grow without rebinding. */
#define GDMR_BUF_POINTS 0u       /* double2 per vertex */
#define GDMR_BUF_VERT_KIND 1u    /* uint per vertex */
#define GDMR_BUF_TRI_V 2u        /* 3 uint per triangle */
#define GDMR_BUF_TRI_N 3u        /* 3 uint per triangle */
#define GDMR_BUF_TRI_SEG 4u      /* 3 uint per triangle */
#define GDMR_BUF_TRI_REGION 5u   /* uint per triangle */
#define GDMR_BUF_SEGMENTS 6u     /* 3 uint per input segment: a, b, marker */
#define GDMR_BUF_SEG_FLAGS 7u    /* uint per input segment: GDMR_SEG_SMALL_* | GDMR_SEG_SHARED_* */
#define GDMR_BUF_REGIONS 8u      /* double2 per region: attribute, max area */
#define GDMR_BUF_CANDS 9u        /* 56-byte candidate records */
#define GDMR_BUF_FOOTPRINT 10u   /* uint pool of footprint triangles */
#define GDMR_BUF_COUNTERS 11u    /* uint counters, see GDMR_CNT_* */
#define GDMR_BUF_EDGE_CLAIM 12u  /* uint per edge slot (4 per triangle): epoch stamp de-duplicating splits and flips */
#define GDMR_BUF_TRI_MARK 13u    /* uint per triangle: epoch in which the triangle was rewritten */
#define GDMR_BUF_FORWARD 14u     /* uint per edge slot (4 per triangle): where a rewritten triangle's old edge went */
#define GDMR_BUF_FLIP_CLAIM 15u  /* uint64 per triangle: (epoch << 32) | ~edge key, atomicMax */
#define GDMR_BUF_WINNERS 16u     /* 4 uint per winner: candidate, new vertex, first new triangle, unused */
#define GDMR_BUF_WORK_IN 17u     /* uint edge references to test for flipping */
#define GDMR_BUF_WORK_OUT 18u    /* uint edge references produced by this round */
#define GDMR_BUF_WORK_FLAG 19u   /* uint per work entry: its canonical key when flippable, else GDMR_NONE */
#define GDMR_BUF_SIZING 20u      /* double: the sizing grid (GDMR_SIZING_* header, then node values), see below */
#define GDMR_BUF_MIS_CLAIM 21u   /* uint64 per triangle: the largest claim key of the device-side MIS (--mis device) */
#define GDMR_BUF_WIN_AT 22u      /* uint per triangle: the device-MIS winner whose footprint starts here, or GDMR_NONE */
#define GDMR_BUF_SCAN 23u        /* 2 uint per scan tile: (winners, new triangles) in it, then their exclusive offsets */
#define GDMR_BUF_LOOP 24u        /* uint: the GPU-resident loop's state block (GDMR_LOOP_*, below) */
#define GDMR_NUM_BUFFERS 25u

/* ---- Pass flags (the `flags` scalar every pass receives) ---------------------------------------------------- */
#define GDMR_PF_SHELLS 1u       /* concentric shells on */
#define GDMR_PF_REGIONAL 2u     /* regional area bounds on */
#define GDMR_PF_NO_BOUNDARY 4u  /* -Y: no Steiner points on boundary segments */
#define GDMR_PF_NO_SEGMENT 8u   /* -YY: none on any segment */
#define GDMR_PF_SIZING 16u      /* a sizing field bounds triangle areas (GDMR_BUF_SIZING) */
#define GDMR_PF_RESIDENT 32u    /* the GPU-resident loop: item counts come from the LOOP block (see pass_n) */
#define GDMR_PF_SWAP_WORK 64u   /* work_in and work_out trade places (the resident loop's odd flip rounds) */
#define GDMR_PF_GRADED 128u     /* graded order (core/refine_options.h graded()): shortest edge first, spaced */
#define GDMR_PF_STAR_SEARCH 256u /* rules_math.h's star search for poor triangles' points (refine/rule_params.h) */

/* In the graded order, a poor triangle's footprint is its cavity plus this many rings of neighbouring triangles
 * (crossing subsegments, capped with the cavity at GDMR_MAX_FOOTPRINT), so no two Steiner points of one
 * iteration land within two triangles of each other: inserted together, such points leave an edge far shorter
 * than their neighbourhood, which the shortest-first order then refines around before anything else. */
#define GDMR_GRADED_RINGS 2u

/* ---- The sizing grid (refine/sizing_field.h) ----------------------------------------------------------------
 * A regular lattice of target edge lengths h, bilinearly interpolated. The buffer holds GDMR_SIZING_HEADER
 * doubles, then nx * ny node values, row by row (node (i, j) at x0 + i / inv_spacing, y0 + j / inv_spacing).
 * A triangle is too large when its area exceeds GDMR_SIZING_AREA_FACTOR h^2 (the equilateral triangle of side h)
 * with h taken at its centroid. */
#define GDMR_SIZING_X0 0u
#define GDMR_SIZING_Y0 1u
#define GDMR_SIZING_INV_SPACING 2u
#define GDMR_SIZING_NX 3u
#define GDMR_SIZING_NY 4u
#define GDMR_SIZING_HEADER 8u
/* sqrt(3) / 4. GLSL needs the LF suffix (a bare literal is a float and loses digits), C++ and CUDA must not have
 * it; glslang defines VULKAN when compiling for Vulkan (and cannot paste a suffix onto a number). */
#ifdef VULKAN
#define GDMR_SIZING_AREA_FACTOR 0.4330127018922193LF
#else
#define GDMR_SIZING_AREA_FACTOR 0.4330127018922193
#endif

/* Counters (uint each, in the COUNTERS buffer). 64-bit sums occupy two slots (low word first). */
#define GDMR_CNT_CANDS 0u        /* candidates appended */
#define GDMR_CNT_FOOTPRINT 1u    /* footprint pool words used */
#define GDMR_CNT_OVERFLOW 2u     /* non-zero: a pool was too small, the pass must be re-run after growing */
#define GDMR_CNT_POOR 3u
#define GDMR_CNT_EXEMPT 4u
#define GDMR_CNT_REJECTED 5u
#define GDMR_CNT_WORST_RATIO 6u  /* float bits of the worst radius-edge ratio (positive floats order as uints) */
#define GDMR_CNT_WORK_OUT 7u     /* entries appended to WORK_OUT */
#define GDMR_CNT_FLIPPABLE 8u    /* flippable entries seen by the mark pass */
#define GDMR_CNT_FLIPS 9u        /* flips applied */
#define GDMR_CNT_QSUM_LO 10u     /* sum of quality * 2^24 over all triangles, 64-bit */
#define GDMR_CNT_QSUM_HI 11u
#define GDMR_CNT_MIS_WINNERS 12u /* winners appended by the device-side MIS */
#define GDMR_CNT_POOR_AREA 13u   /* poor triangles that exceed an area bound (the rest are poor by angle alone) */
#define GDMR_NUM_COUNTERS 16u
#define GDMR_QUALITY_SCALE 16777216.0 /* 2^24: fixed point for the deterministic quality sum */

/* ---- Device-side MIS (refine/mis.h ClaimMis) ------------------------------------------------------------------
 * Every candidate claims its footprint triangles with a 64-bit key, atomicMax; a candidate holding all of them wins.
 * The key orders like the host MIS: bit 63 set for segment splits (they go first), bits 32..62 the high word of the
 * priority's IEEE bits without the sign (larger priority first; truncation keeps the order monotone and is exact on
 * every backend), bits 0..31 the complement of the source id (smaller source first). Sources are unique within one
 * classify pass, so keys are too. */

/* ---- The GPU-resident loop (--mis device; refine/driver.cpp Refiner::iterate_resident) ---------------------------
 * Whole iterations are recorded into one submit. Between passes a one-invocation `loop_plan` pass reads the
 * counters the last pass left, decides what comes next and writes it as dispatch slots: {groups_x, 1, 1, n}, the
 * first three read by vkCmdDispatchIndirect (CUDA: a grid-stride launch), n by the pass itself (pass_n(): with
 * GDMR_PF_RESIDENT a pass's count is slot[pc.base].n instead of pc.n). A pass with no work gets 0 groups, so the
 * recorded sequence needs no branch on the host. Once `halt` is set every later slot is empty: the host reads
 * the block after the submit and learns why (GDMR_HALT_*). Epochs, capacities and the work-list parity of each
 * pass are fixed when the batch is recorded. Slots (4 uints each): */
#define GDMR_SLOT_TRIS 0u      /* every triangle (classify_segments; local size 128) */
#define GDMR_SLOT_CLASSIFY 1u  /* every triangle when no subsegment is encroached, else nothing (classify_triangles, census) */
#define GDMR_SLOT_CANDS 2u     /* the candidates (mis_claim, mis_check) */
#define GDMR_SLOT_SCAN 3u      /* one group per scan tile of GDMR_SCAN_TILE triangles (scan_reduce, scan_emit) */
#define GDMR_SLOT_WINNERS 4u   /* the winners (insert, insert_link) */
#define GDMR_SLOT_WORK 5u      /* the flip work list (flip_mark, flip_apply, flip_link) */
#define GDMR_NUM_SLOTS 6u
#define GDMR_LOOP_NT 24u          /* triangles now */
#define GDMR_LOOP_NV 25u          /* vertices now */
#define GDMR_LOOP_HALT 26u        /* GDMR_HALT_*: non-zero empties every later slot of the batch */
#define GDMR_LOOP_DONE 27u        /* iterations completed in this batch (the stats records written) */
#define GDMR_LOOP_ROOM 28u        /* Steiner points still allowed (0xFFFFFFFF: no cap) */
#define GDMR_LOOP_STOP_LO 29u     /* the mean-quality stop as the bits of a double (0: none) */
#define GDMR_LOOP_STOP_HI 30u
#define GDMR_LOOP_CAP_TRIS 31u    /* capacities the host guaranteed for this batch: triangles, */
#define GDMR_LOOP_CAP_VERTS 32u   /* vertices, */
#define GDMR_LOOP_CAP_WORK 33u    /* flip work-list entries (each list; >= 2 triangles: a flip round queues <= 4 per flip), */
#define GDMR_LOOP_CAP_WINNERS 34u /* winner records */
#define GDMR_LOOP_CAPPED 35u      /* 1: the Steiner cap cut this iteration's set (halt after its flips) */
#define GDMR_LOOP_NEED_TRIS 36u   /* on GDMR_HALT_GROW: the triangles, vertices and winners the iteration needed */
#define GDMR_LOOP_NEED_VERTS 37u
#define GDMR_LOOP_NEED_WINNERS 38u
#define GDMR_LOOP_WINNERS 39u     /* this iteration's winners after the cap */
#define GDMR_LOOP_PENDING_WORK 40u /* on GDMR_HALT_FLIPS: entries of the work list left (in WORK_OUT) */
#define GDMR_LOOP_STATS 48u       /* GDMR_STAT_WORDS uints per iteration of the batch, from here */
#define GDMR_STAT_SEGMENT_PHASE 0u
#define GDMR_STAT_CANDIDATES 1u
#define GDMR_STAT_WINNERS 2u
#define GDMR_STAT_FLIPS 3u
#define GDMR_STAT_TRIANGLES 4u
#define GDMR_STAT_POOR 5u
#define GDMR_STAT_EXEMPT 6u
#define GDMR_STAT_REJECTED 7u
#define GDMR_STAT_WORST_RATIO 8u
#define GDMR_STAT_QSUM_LO 9u
#define GDMR_STAT_QSUM_HI 10u
#define GDMR_STAT_ROUNDS 11u      /* flip rounds that found a flippable edge */
#define GDMR_STAT_POOR_AREA 12u
#define GDMR_STAT_WORDS 13u
#define GDMR_LOOP_WORDS(batch) (GDMR_LOOP_STATS + GDMR_STAT_WORDS * ((batch) + 1u))
/* Why a batch stopped early. */
#define GDMR_HALT_NONE 0u
#define GDMR_HALT_CONVERGED 1u     /* no candidate left: the stats record past the last completed iteration holds the census */
#define GDMR_HALT_MEAN_QUALITY 2u  /* the mean quality reached the stop (census as for CONVERGED) */
#define GDMR_HALT_STEINER 3u       /* the Steiner cap cut the last completed iteration */
#define GDMR_HALT_GROW 4u          /* a pool or mesh array needs room: the mesh is untouched since the last completed
                                      iteration, which the host re-runs after growing (counters and NEED_* say what) */
#define GDMR_HALT_FLIPS 5u         /* the last completed iteration's recorded flip rounds ran out: its work list is
                                      left for the host's flip rounds */
#define GDMR_HALT_ERROR 6u         /* a flip work list overflowed its guaranteed capacity: a bug, never input */
/* loop_plan steps (its pc.n) */
#define GDMR_PLAN_BEGIN 0u         /* start of an iteration: slot TRIS, counters cleared */
#define GDMR_PLAN_SEGMENTS 1u      /* after classify_segments: segment phase or classify the triangles */
#define GDMR_PLAN_TRIANGLES 2u     /* after classify_triangles + census: stop tests, slot CANDS */
#define GDMR_PLAN_EMITTED 3u       /* after scan_emit: the new counts, slot WINNERS */
#define GDMR_PLAN_INSERTED 4u      /* after insert_link: slot WORK */
#define GDMR_PLAN_FLIPPED 5u       /* after a flip round: slot WORK for the next round */
#define GDMR_PLAN_END 6u           /* end of an iteration */
#define GDMR_SCAN_TILE 2048u       /* triangles per scan tile: 256 invocations x 8 */

/* Bounded per-thread work on the GPU. */
#define GDMR_WALK_LIMIT 4096u    /* steps of a point-location walk before it gives up (the candidate is skipped) */

#endif /* GDMR_LAYOUT_H */
