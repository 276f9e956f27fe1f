// Triangle rewrites shared by the insertion and flip kernels: shaders/topology.glsl. A rewrite takes two launches:
//   1. the owner of a conflict-free group of triangles rewrites them, leaving each outer edge's neighbour
//      reference as it was (pointing at the neighbour's old edge), records in `forward` where its own old edges
//      went, and stamps its old triangles with the epoch in `tri_mark`;
//   2. link_outer_edge() then repairs each outer edge: if the neighbour was rewritten in the same epoch, its old
//      edge moved and `forward` says where; otherwise the neighbour is untouched and gets pointed back at us.
// Each slot is written by exactly one thread in each launch, and a launch boundary orders the two, so no two
// threads race on a slot.
#pragma once
#include "backends/cuda/cuda_mesh.cuh"

namespace gdmr::cuda {

__device__ inline void set_tri(const DeviceMesh& m, u32 t, u32 a, u32 b, u32 c) {
  m.tri_v[3u * t] = a;
  m.tri_v[3u * t + 1u] = b;
  m.tri_v[3u * t + 2u] = c;
}
__device__ inline void set_edge_raw(const DeviceMesh& m, u32 e, u32 twin, u32 seg) {
  m.tri_n[DeviceMesh::e_slot(e)] = twin;
  m.tri_seg[DeviceMesh::e_slot(e)] = seg;
}
__device__ inline void link_inner(const DeviceMesh& m, u32 e, u32 f, u32 seg) {
  set_edge_raw(m, e, f, seg);
  set_edge_raw(m, f, e, seg);
}

__device__ inline void link_outer_edge(const DeviceMesh& m, u32 e) {
  const u32 r = m.tri_n[DeviceMesh::e_slot(e)];
  if (r == GDMR_NONE) return;
  if (m.tri_mark[DeviceMesh::e_tri(r)] == m.pc.epoch) m.tri_n[DeviceMesh::e_slot(e)] = m.forward[r];
  else m.tri_n[DeviceMesh::e_slot(r)] = e;
}

// A triangle's vertices, neighbours and segment marks rotated so that local edge 0 is its edge i.
struct Tri {
  u32 v0, v1, v2, n0, n1, n2, s0, s1, s2;
};
__device__ inline Tri read_rotated(const DeviceMesh& m, u32 t, u32 i) {
  const u32 j1 = (i + 1u) % 3u, j2 = (i + 2u) % 3u;
  Tri r;
  r.v0 = m.tv(t, i);
  r.v1 = m.tv(t, j1);
  r.v2 = m.tv(t, j2);
  r.n0 = m.tri_n[3u * t + i];
  r.n1 = m.tri_n[3u * t + j1];
  r.n2 = m.tri_n[3u * t + j2];
  r.s0 = m.tri_seg[3u * t + i];
  r.s1 = m.tri_seg[3u * t + j1];
  r.s2 = m.tri_seg[3u * t + j2];
  return r;
}

}  // namespace gdmr::cuda
