// Device access to the mesh for the CUDA passes: typed views of the buffer table (GDMR_BUF_* order) and the
// accessors of shaders/mesh.glsl, name for name (P, tv, e_tri, e_org, e_twin, e_canon, work_push, ...), so each
// kernel reads like its GLSL twin.
#pragma once
#include <cstdint>

#include "backends/cuda/cuda_pass.h"
#include "core/layout.h"

namespace gdmr::cuda {

using u32 = uint32_t;
using u64 = unsigned long long;  // the type CUDA's 64-bit atomics take

struct DeviceMesh {
  double2* points;
  u32* vert_kind;
  u32* tri_v;
  u32* tri_n;
  u32* tri_seg;
  u32* tri_region;
  const u32* segments;
  const u32* seg_flags;
  const double2* regions;
  DeviceCandidate* cands;
  u32* footprint;
  u32* counters;
  u64* counters64;  // the same counters buffer, as 64-bit words (GDMR_CNT_QSUM_LO / 2)
  u32* edge_claim;
  u32* tri_mark;
  u32* forward;
  u64* flip_claim;
  const u32* winners;
  const u32* work_in;
  u32* work_out;
  u32* work_flag;
  const double* sizing;
  u64* mis_claim;
  u32* win_at;
  u32* scan;
  u32* loop;
  PassParams pc;
  u32 n;  // items in this launch: pc.n, or in the resident loop the count in dispatch slot pc.base (pass_n in GLSL)

  __device__ explicit DeviceMesh(const PassArgs& a)
      : points(static_cast<double2*>(a.buf[GDMR_BUF_POINTS])),
        vert_kind(static_cast<u32*>(a.buf[GDMR_BUF_VERT_KIND])),
        tri_v(static_cast<u32*>(a.buf[GDMR_BUF_TRI_V])),
        tri_n(static_cast<u32*>(a.buf[GDMR_BUF_TRI_N])),
        tri_seg(static_cast<u32*>(a.buf[GDMR_BUF_TRI_SEG])),
        tri_region(static_cast<u32*>(a.buf[GDMR_BUF_TRI_REGION])),
        segments(static_cast<const u32*>(a.buf[GDMR_BUF_SEGMENTS])),
        seg_flags(static_cast<const u32*>(a.buf[GDMR_BUF_SEG_FLAGS])),
        regions(static_cast<const double2*>(a.buf[GDMR_BUF_REGIONS])),
        cands(static_cast<DeviceCandidate*>(a.buf[GDMR_BUF_CANDS])),
        footprint(static_cast<u32*>(a.buf[GDMR_BUF_FOOTPRINT])),
        counters(static_cast<u32*>(a.buf[GDMR_BUF_COUNTERS])),
        counters64(static_cast<u64*>(a.buf[GDMR_BUF_COUNTERS])),
        edge_claim(static_cast<u32*>(a.buf[GDMR_BUF_EDGE_CLAIM])),
        tri_mark(static_cast<u32*>(a.buf[GDMR_BUF_TRI_MARK])),
        forward(static_cast<u32*>(a.buf[GDMR_BUF_FORWARD])),
        flip_claim(static_cast<u64*>(a.buf[GDMR_BUF_FLIP_CLAIM])),
        winners(static_cast<const u32*>(a.buf[GDMR_BUF_WINNERS])),
        // The resident loop's odd flip rounds read the work lists crossed (GDMR_PF_SWAP_WORK), as the GLSL does.
        work_in(static_cast<const u32*>(a.buf[(a.p.flags & GDMR_PF_SWAP_WORK) ? GDMR_BUF_WORK_OUT : GDMR_BUF_WORK_IN])),
        work_out(static_cast<u32*>(a.buf[(a.p.flags & GDMR_PF_SWAP_WORK) ? GDMR_BUF_WORK_IN : GDMR_BUF_WORK_OUT])),
        work_flag(static_cast<u32*>(a.buf[GDMR_BUF_WORK_FLAG])),
        sizing(static_cast<const double*>(a.buf[GDMR_BUF_SIZING])),
        mis_claim(static_cast<u64*>(a.buf[GDMR_BUF_MIS_CLAIM])),
        win_at(static_cast<u32*>(a.buf[GDMR_BUF_WIN_AT])),
        scan(static_cast<u32*>(a.buf[GDMR_BUF_SCAN])),
        loop(static_cast<u32*>(a.buf[GDMR_BUF_LOOP])),
        pc(a.p),
        n((a.p.flags & GDMR_PF_RESIDENT) ? loop[4u * a.p.base + 3u] : a.p.n) {}

  __device__ double2 P(u32 v) const { return points[v]; }
  __device__ u32 tv(u32 t, u32 i) const { return tri_v[3u * t + i]; }
  __device__ static u32 e_tri(u32 e) { return GDMR_EDGE_TRI(e); }
  __device__ static u32 e_idx(u32 e) { return GDMR_EDGE_IDX(e); }
  __device__ static u32 e_slot(u32 e) { return 3u * GDMR_EDGE_TRI(e) + GDMR_EDGE_IDX(e); }
  __device__ u32 e_org(u32 e) const { return tri_v[3u * e_tri(e) + e_idx(e)]; }
  __device__ u32 e_dst(u32 e) const { return tri_v[3u * e_tri(e) + (e_idx(e) + 1u) % 3u]; }
  __device__ u32 e_apex(u32 e) const { return tri_v[3u * e_tri(e) + (e_idx(e) + 2u) % 3u]; }
  __device__ u32 e_twin(u32 e) const { return tri_n[e_slot(e)]; }
  __device__ u32 e_seg(u32 e) const { return tri_seg[e_slot(e)]; }
  // The representative of an edge: the smaller of its two references.
  __device__ u32 e_canon(u32 e) const {
    const u32 tw = e_twin(e);
    return (tw != GDMR_NONE && tw < e) ? tw : e;
  }

  // Work-list append (the flip passes' edge lists); an overflow is reported, never written out of bounds.
  __device__ void work_push(u32 e) const {
    const u32 k = atomicAdd(&counters[GDMR_CNT_WORK_OUT], 1u);
    if (k < pc.work_capacity) work_out[k] = e;
    else atomicOr(&counters[GDMR_CNT_OVERFLOW], 4u);
  }
};

__device__ inline bool same_point(double2 a, double2 b) { return a.x == b.x && a.y == b.y; }

}  // namespace gdmr::cuda
