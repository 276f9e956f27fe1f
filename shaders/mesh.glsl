/* gdmr mesh access for the refinement passes: the buffer table, push constants and typed accessors.
 * Every pass includes this first. Buffers are reached through device addresses listed in a table
 * (GDMR_BUF_* in layout.h), so no array is capped by one binding's range and buffers grow without rebinding. */
#extension GL_EXT_buffer_reference : require
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_shader_atomic_int64 : require

#include "layout.h"

/* The one push-constant block of every pass (80 bytes); mirrored by struct PassParams in
 * src/engine/backends/vulkan/vk_backend.cpp and src/engine/backends/cuda/cuda_pass.h. */
layout(push_constant) uniform PassParams {
  uint64_t table;        /* address of the buffer table */
  double ratio_bound2;   /* squared radius-edge bound (1 / (4 sin^2 theta)); +inf when no angle bound */
  double off_constant;   /* steiner_point's off (rules_math.h): 0.475 cot(theta / 2), 0: circumcentres */
  double lens;           /* encroaches' lens: cos^2(2 theta), 0: diametral circles */
  double max_area;       /* global area bound, <= 0: none */
  uint n;                /* items in this dispatch */
  uint epoch;            /* increases with every pass that stamps buffers */
  uint num_triangles;
  uint num_vertices;
  uint num_segments;
  uint flags;            /* GDMR_PF_* */
  uint cand_capacity;
  uint fp_capacity;
  uint work_capacity;
  uint base;
} pc;

/* GDMR_PF_* flag bits: core/layout.h. */

/* Candidate record, std430, 56 bytes: matches struct Candidate in src/engine/refine/candidates.h. */
struct GpuCandidate {
  double px, py;
  double priority;
  uint kind, loc, where, source, segment, fp_begin, fp_count, new_triangles;
};

layout(buffer_reference, std430, buffer_reference_align = 8) buffer TableRef { uint64_t addr[]; };
layout(buffer_reference, std430, buffer_reference_align = 4) buffer UintRef { uint v[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer U64Ref { uint64_t v[]; };
layout(buffer_reference, std430, buffer_reference_align = 16) buffer Dvec2Ref { dvec2 v[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer DoubleRef { double v[]; };
layout(buffer_reference, std430, buffer_reference_align = 8) buffer CandRef { GpuCandidate v[]; };

/* Element i of an array, its address computed in 64 bits: at_u(g_tri_v, k).v[0], never g_tri_v.v[k] (one name per
 * reference type: glslang does not overload on them). NVIDIA's Vulkan compiler computes the byte offset of
 * ref.v[i] in 32 bits, so past 4 GiB an access wraps to the start of the buffer: at 502M triangles the candidate
 * pool (56 bytes each) passed 4 GiB, its records overwrote each other, and the passes then looped on the corrupted
 * mesh (docs/BENCHMARKS.md, runs 15 and 21). The loads and stores themselves ran at full speed there
 * (bench_vk_memory), which is why the wrap went unseen. */
UintRef at_u(UintRef b, uint i) { return UintRef(uint64_t(b) + 4ul * uint64_t(i)); }
U64Ref at_u64(U64Ref b, uint i) { return U64Ref(uint64_t(b) + 8ul * uint64_t(i)); }
Dvec2Ref at_d2(Dvec2Ref b, uint i) { return Dvec2Ref(uint64_t(b) + 16ul * uint64_t(i)); }
DoubleRef at_d(DoubleRef b, uint i) { return DoubleRef(uint64_t(b) + 8ul * uint64_t(i)); }
CandRef at_c(CandRef b, uint i) { return CandRef(uint64_t(b) + 56ul * uint64_t(i)); }

Dvec2Ref g_points, g_regions;
DoubleRef g_sizing;
UintRef g_vert_kind, g_tri_v, g_tri_n, g_tri_seg, g_tri_region, g_segments, g_seg_flags, g_footprint, g_counters,
    g_edge_claim, g_tri_mark, g_forward, g_winners, g_work_in, g_work_out, g_work_flag, g_win_at, g_scan, g_loop;
U64Ref g_flip_claim, g_counters64, g_mis_claim;
CandRef g_cands;

void bind_buffers() {
  TableRef t = TableRef(pc.table);
  g_points = Dvec2Ref(t.addr[GDMR_BUF_POINTS]);
  g_vert_kind = UintRef(t.addr[GDMR_BUF_VERT_KIND]);
  g_tri_v = UintRef(t.addr[GDMR_BUF_TRI_V]);
  g_tri_n = UintRef(t.addr[GDMR_BUF_TRI_N]);
  g_tri_seg = UintRef(t.addr[GDMR_BUF_TRI_SEG]);
  g_tri_region = UintRef(t.addr[GDMR_BUF_TRI_REGION]);
  g_segments = UintRef(t.addr[GDMR_BUF_SEGMENTS]);
  g_seg_flags = UintRef(t.addr[GDMR_BUF_SEG_FLAGS]);
  g_regions = Dvec2Ref(t.addr[GDMR_BUF_REGIONS]);
  g_cands = CandRef(t.addr[GDMR_BUF_CANDS]);
  g_footprint = UintRef(t.addr[GDMR_BUF_FOOTPRINT]);
  g_counters = UintRef(t.addr[GDMR_BUF_COUNTERS]);
  g_counters64 = U64Ref(t.addr[GDMR_BUF_COUNTERS]);
  g_edge_claim = UintRef(t.addr[GDMR_BUF_EDGE_CLAIM]);
  g_tri_mark = UintRef(t.addr[GDMR_BUF_TRI_MARK]);
  g_forward = UintRef(t.addr[GDMR_BUF_FORWARD]);
  g_flip_claim = U64Ref(t.addr[GDMR_BUF_FLIP_CLAIM]);
  g_winners = UintRef(t.addr[GDMR_BUF_WINNERS]);
  /* The resident loop cannot swap the table's entries between flip rounds: odd rounds read them crossed. */
  bool swap = (pc.flags & GDMR_PF_SWAP_WORK) != 0u;
  g_work_in = UintRef(t.addr[swap ? GDMR_BUF_WORK_OUT : GDMR_BUF_WORK_IN]);
  g_work_out = UintRef(t.addr[swap ? GDMR_BUF_WORK_IN : GDMR_BUF_WORK_OUT]);
  g_work_flag = UintRef(t.addr[GDMR_BUF_WORK_FLAG]);
  g_sizing = DoubleRef(t.addr[GDMR_BUF_SIZING]);
  g_mis_claim = U64Ref(t.addr[GDMR_BUF_MIS_CLAIM]);
  g_win_at = UintRef(t.addr[GDMR_BUF_WIN_AT]);
  g_scan = UintRef(t.addr[GDMR_BUF_SCAN]);
  g_loop = UintRef(t.addr[GDMR_BUF_LOOP]);
}

/* Items in this dispatch: from the push constants, or in the resident loop from the dispatch slot pc.base that
 * loop_plan wrote (layout.h, "The GPU-resident loop"). */
uint pass_n() { return (pc.flags & GDMR_PF_RESIDENT) != 0u ? at_u(g_loop, 4u * pc.base + 3u).v[0] : pc.n; }

dvec2 P(uint v) { return at_d2(g_points, v).v[0]; }
uint tv(uint t, uint i) { return at_u(g_tri_v, 3u * t + i).v[0]; }
uint e_tri(uint e) { return GDMR_EDGE_TRI(e); }
uint e_idx(uint e) { return GDMR_EDGE_IDX(e); }
uint e_slot(uint e) { return 3u * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e); }
uint e_org(uint e) { return at_u(g_tri_v, 3u * e_tri(e) + e_idx(e)).v[0]; }
uint e_dst(uint e) { return at_u(g_tri_v, 3u * e_tri(e) + (e_idx(e) + 1u) % 3u).v[0]; }
uint e_apex(uint e) { return at_u(g_tri_v, 3u * e_tri(e) + (e_idx(e) + 2u) % 3u).v[0]; }
uint e_twin(uint e) { return at_u(g_tri_n, e_slot(e)).v[0]; }
uint e_seg(uint e) { return at_u(g_tri_seg, e_slot(e)).v[0]; }
/* The representative of an edge: the smaller of its two references. */
uint e_canon(uint e) {
  uint tw = e_twin(e);
  return (tw != GDMR_NONE && tw < e) ? tw : e;
}

/* Work-list append (the flip passes' edge lists). */
void work_push(uint e) {
  uint k = atomicAdd(at_u(g_counters, GDMR_CNT_WORK_OUT).v[0], 1u);
  if (k < pc.work_capacity) at_u(g_work_out, k).v[0] = e;
  else atomicOr(at_u(g_counters, GDMR_CNT_OVERFLOW).v[0], 4u);
}
