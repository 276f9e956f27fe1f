// The refinement passes as CUDA kernels, one per GLSL compute shader (shaders/*.comp), mirroring each decision
// for decision, so the CUDA backend produces the Vulkan backend's (and the serial reference's) meshes. One thread
// per item, 128 threads per block, as the shaders' local_size_x. The one departure: classify_triangles does not
// seed a cavity with the triangle across an edge that has none (the GLSL would read outside the buffer there, on
// a mesh no valid input produces).
#include <cstdint>

#include "backends/cuda/cuda_locate.cuh"
#include "backends/cuda/cuda_loop.cuh"
#include "backends/cuda/cuda_mesh.cuh"
#include "backends/cuda/cuda_pass.h"
#include "backends/cuda/cuda_predicates.cuh"
#include "backends/cuda/cuda_rules.cuh"
#include "backends/cuda/cuda_star_search.cuh"
#include "backends/cuda/cuda_topology.cuh"

namespace gdmr::cuda {
namespace {

constexpr u32 kBlock = 128;

__device__ inline u32 thread_id() { return blockIdx.x * blockDim.x + threadIdx.x; }

__device__ inline u32 warp_sum(u32 x) {
  for (int off = 16; off > 0; off >>= 1) x += __shfl_xor_sync(0xFFFFFFFFu, x, off);
  return x;
}

// census.comp: poor and exempt counts, the worst radius-edge ratio and the quality sum in fixed point (integer
// sums, so the total does not depend on the order threads add). Every thread of a warp reaches the reduction.
// Triangle t of a census chunk (t may be past the end: every thread of a warp reaches the reduction).
__device__ void census_item(const DeviceMesh& m, const u32 t) {
  u32 qfixed = 0u, poor = 0u, exempt = 0u, poor_area = 0u;
  if (t < m.n) {
    const TriStatus s = triangle_status(m, t);
    qfixed = static_cast<u32>(fmax(quality(s.sh), 0.0) * GDMR_QUALITY_SCALE);
    if (s.status == kTriPoor) {
      poor = 1u;
      poor_area = s.bad_area ? 1u : 0u;
      atomicMax(&m.counters[GDMR_CNT_WORST_RATIO], __float_as_uint(static_cast<float>(sqrt(s.re2))));
    }
    if (s.status == kTriExempt) exempt = 1u;
  }
  const u32 qsum = warp_sum(qfixed), npoor = warp_sum(poor), nexempt = warp_sum(exempt), narea = warp_sum(poor_area);
  if ((threadIdx.x & 31u) == 0u) {
    atomicAdd(&m.counters64[GDMR_CNT_QSUM_LO / 2u], static_cast<u64>(qsum));
    if (npoor != 0u) atomicAdd(&m.counters[GDMR_CNT_POOR], npoor);
    if (nexempt != 0u) atomicAdd(&m.counters[GDMR_CNT_EXEMPT], nexempt);
    if (narea != 0u) atomicAdd(&m.counters[GDMR_CNT_POOR_AREA], narea);
  }
}
__global__ void __launch_bounds__(kBlock) census_kernel(const __grid_constant__ PassArgs args) {
  const DeviceMesh m(args);
  // Grid-stride over whole blocks, so every thread of a warp reaches each reduction.
  for (u32 base = blockIdx.x * blockDim.x; base < m.n; base += gridDim.x * blockDim.x) census_item(m, base + threadIdx.x);
}

// classify_segments.comp: every subsegment whose diametral circle strictly holds the apex of an adjacent triangle
// becomes a split candidate; each subsegment is examined once, from its canonical side. One thread per triangle.
__device__ void classify_segments_item(const DeviceMesh& m, const u32 t) {
  Cavity cav;
  for (u32 i = 0u; i < 3u; ++i) {
    const u32 e = GDMR_EDGE_REF(t, i);
    if (m.e_seg(e) == GDMR_NONE) continue;
    const u32 tw = m.e_twin(e);
    if (tw != GDMR_NONE && tw < e) continue;
    const double2 a = m.P(m.e_org(e)), b = m.P(m.e_dst(e));
    const bool hit =
        encroaches(a, b, m.P(m.e_apex(e)), m.pc.lens) || (tw != GDMR_NONE && encroaches(a, b, m.P(m.e_apex(tw)), m.pc.lens));
    if (hit) emit_split(m, cav, e);
  }
}

// classify_triangles.comp: a candidate for every poor triangle, its Steiner point (steiner_point: off-centre or
// circumcentre) located by a walk, with its cavity as footprint; or, when the point lies beyond or on a
// subsegment, or encroaches one, that subsegment's split instead. One thread per triangle.
__device__ void classify_triangles_item(const DeviceMesh& m, const u32 t) {
  const TriStatus s = triangle_status(m, t);
  if (s.status != kTriPoor) return;
  if (below_resolution(m.P(m.tv(t, 0u)), m.P(m.tv(t, 1u)), m.P(m.tv(t, 2u)), s.sh)) return;
  double2 cc = steiner_point(m.P(m.tv(t, 0u)), m.P(m.tv(t, 1u)), m.P(m.tv(t, 2u)), m.pc.off_constant);
  if ((m.pc.flags & GDMR_PF_STAR_SEARCH) != 0u && s.bad_angle && !s.bad_area) cc = star_search(m, t, cc, s.sh);
  const bool graded = (m.pc.flags & GDMR_PF_GRADED) != 0u;
  const double priority = triangle_priority(graded, s.bad_angle, s.bad_area, s.re2, m.pc.ratio_bound2, s.sh, s.amax);
  u32 where = GDMR_NONE;
  const u32 kind = locate_from(m, t, cc, where);
  if (kind == kLocLost || kind == kLocOnVertex) return;
  Cavity cav;
  if (kind == kLocBlocked || (kind == kLocOnEdge && m.e_seg(where) != GDMR_NONE)) {
    // The circumcentre lies beyond (or on) a subsegment: split that instead.
    atomicAdd(&m.counters[GDMR_CNT_REJECTED], 1u);
    emit_split(m, cav, where);
    return;
  }
  // A triangle that is too large: its point is held to the diametral circle (classify_triangles.comp says why).
  const double lens = s.bad_area ? 0.0 : m.pc.lens;
  u32 loc;
  if (kind == kLocOnEdge) {
    loc = GDMR_LOC_ON_EDGE;
    // An unconstrained edge always has a twin in a valid mesh; the GLSL seeds e_tri(twin) unguarded.
    const u32 tw = m.e_twin(where);
    cav.grow(m, cc, DeviceMesh::e_tri(where), tw == GDMR_NONE ? GDMR_NONE : DeviceMesh::e_tri(tw), lens);
  } else {
    loc = GDMR_LOC_IN_TRIANGLE;
    cav.grow(m, cc, where, GDMR_NONE, lens);
  }
  if (cav.encroached != GDMR_NONE) {
    atomicAdd(&m.counters[GDMR_CNT_REJECTED], 1u);
    emit_split(m, cav, cav.encroached);
    return;
  }
  if (graded) cav.add_rings(m, GDMR_GRADED_RINGS);
  emit_candidate(m, cav, cc, priority, GDMR_CAND_CIRCUMCENTER, loc, where, t, GDMR_NONE);
}

// insert.comp: inserts each winner (their footprints are disjoint). Winner w brings its new vertex id and first
// new triangle from the host, allocated in the serial reference's order, so every backend builds the same arrays.
// Outer edges are linked by insert_link_kernel. One thread per winner.
__device__ void insert_item(const DeviceMesh& m, const u32 w) {
  const DeviceCandidate c = m.cands[m.winners[4u * w]];
  const u32 p = m.winners[4u * w + 1u], nt = m.winners[4u * w + 2u];
  m.points[p] = make_double2(c.px, c.py);
  if (c.loc == GDMR_LOC_IN_TRIANGLE) {
    const u32 t = c.where, t1 = nt, t2 = nt + 1u;
    const Tri o = read_rotated(m, t, 0u);
    const u32 r = m.tri_region[t];
    m.vert_kind[p] = GDMR_VERT_FREE;
    m.tri_region[t1] = r;
    m.tri_region[t2] = r;
    set_tri(m, t, o.v0, o.v1, p);
    set_tri(m, t1, o.v1, o.v2, p);
    set_tri(m, t2, o.v2, o.v0, p);
    set_edge_raw(m, GDMR_EDGE_REF(t, 0u), o.n0, o.s0);
    set_edge_raw(m, GDMR_EDGE_REF(t1, 0u), o.n1, o.s1);
    set_edge_raw(m, GDMR_EDGE_REF(t2, 0u), o.n2, o.s2);
    link_inner(m, GDMR_EDGE_REF(t, 1u), GDMR_EDGE_REF(t1, 2u), GDMR_NONE);
    link_inner(m, GDMR_EDGE_REF(t1, 1u), GDMR_EDGE_REF(t2, 2u), GDMR_NONE);
    link_inner(m, GDMR_EDGE_REF(t2, 1u), GDMR_EDGE_REF(t, 2u), GDMR_NONE);
    m.forward[GDMR_EDGE_REF(t, 0u)] = GDMR_EDGE_REF(t, 0u);
    m.forward[GDMR_EDGE_REF(t, 1u)] = GDMR_EDGE_REF(t1, 0u);
    m.forward[GDMR_EDGE_REF(t, 2u)] = GDMR_EDGE_REF(t2, 0u);
    m.tri_mark[t] = m.pc.epoch;
    return;
  }
  // On an edge: t = (a, b, c) with the split edge a->b as local edge 0; u = (b, a, d) across it, if any.
  const u32 e = c.where;
  const u32 t = DeviceMesh::e_tri(e), i = DeviceMesh::e_idx(e), u_ref = m.e_twin(e);
  const Tri o = read_rotated(m, t, i);
  const u32 seg = o.s0, t1 = nt;
  m.vert_kind[p] = seg == GDMR_NONE ? GDMR_VERT_FREE : seg;
  m.tri_region[t1] = m.tri_region[t];
  set_tri(m, t, o.v0, p, o.v2);
  set_tri(m, t1, p, o.v1, o.v2);
  set_edge_raw(m, GDMR_EDGE_REF(t, 2u), o.n2, o.s2);
  set_edge_raw(m, GDMR_EDGE_REF(t1, 1u), o.n1, o.s1);
  link_inner(m, GDMR_EDGE_REF(t, 1u), GDMR_EDGE_REF(t1, 2u), GDMR_NONE);
  m.forward[GDMR_EDGE_REF(t, (i + 1u) % 3u)] = GDMR_EDGE_REF(t1, 1u);
  m.forward[GDMR_EDGE_REF(t, (i + 2u) % 3u)] = GDMR_EDGE_REF(t, 2u);
  m.tri_mark[t] = m.pc.epoch;
  if (u_ref == GDMR_NONE) {
    set_edge_raw(m, GDMR_EDGE_REF(t, 0u), GDMR_NONE, seg);
    set_edge_raw(m, GDMR_EDGE_REF(t1, 0u), GDMR_NONE, seg);
    return;
  }
  const u32 u = DeviceMesh::e_tri(u_ref), j = DeviceMesh::e_idx(u_ref), u1 = nt + 1u;
  const Tri q = read_rotated(m, u, j);
  m.tri_region[u1] = m.tri_region[u];
  set_tri(m, u, q.v0, p, q.v2);
  set_tri(m, u1, p, q.v1, q.v2);
  set_edge_raw(m, GDMR_EDGE_REF(u, 2u), q.n2, q.s2);
  set_edge_raw(m, GDMR_EDGE_REF(u1, 1u), q.n1, q.s1);
  link_inner(m, GDMR_EDGE_REF(u, 1u), GDMR_EDGE_REF(u1, 2u), GDMR_NONE);
  link_inner(m, GDMR_EDGE_REF(t, 0u), GDMR_EDGE_REF(u1, 0u), seg);
  link_inner(m, GDMR_EDGE_REF(t1, 0u), GDMR_EDGE_REF(u, 0u), seg);
  m.forward[GDMR_EDGE_REF(u, (j + 1u) % 3u)] = GDMR_EDGE_REF(u1, 1u);
  m.forward[GDMR_EDGE_REF(u, (j + 2u) % 3u)] = GDMR_EDGE_REF(u, 2u);
  m.tri_mark[u] = m.pc.epoch;
}

// insert_link.comp: links the outer edges of every winner's new triangles and queues the edges that may have
// become non-Delaunay for the flip passes. One thread per winner.
__device__ void insert_link_item(const DeviceMesh& m, const u32 w) {
  const DeviceCandidate& c = m.cands[m.winners[4u * w]];
  const u32 nt = m.winners[4u * w + 2u];
  if (c.loc == GDMR_LOC_IN_TRIANGLE) {
    const u32 t = c.where;
    const u32 outer[3] = {GDMR_EDGE_REF(t, 0u), GDMR_EDGE_REF(nt, 0u), GDMR_EDGE_REF(nt + 1u, 0u)};
    for (u32 k = 0u; k < 3u; ++k) {
      link_outer_edge(m, outer[k]);
      m.work_push(outer[k]);
    }
    return;
  }
  const u32 t = DeviceMesh::e_tri(c.where), t1 = nt;
  const bool has_u = m.tri_n[3u * t] != GDMR_NONE;  // edge 0 of t is now a->p, twin of u1's p->a
  link_outer_edge(m, GDMR_EDGE_REF(t, 2u));
  link_outer_edge(m, GDMR_EDGE_REF(t1, 1u));
  m.work_push(GDMR_EDGE_REF(t, 2u));
  m.work_push(GDMR_EDGE_REF(t1, 1u));
  m.work_push(GDMR_EDGE_REF(t, 0u));
  m.work_push(GDMR_EDGE_REF(t1, 0u));
  if (!has_u) return;
  const u32 u = DeviceMesh::e_tri(m.tri_n[3u * t1]), u1 = nt + 1u;  // t1's p->b is twinned with u's b->p
  link_outer_edge(m, GDMR_EDGE_REF(u, 2u));
  link_outer_edge(m, GDMR_EDGE_REF(u1, 1u));
  m.work_push(GDMR_EDGE_REF(u, 2u));
  m.work_push(GDMR_EDGE_REF(u1, 1u));
}

// flip_mark.comp: every queued edge that fails the exact incircle test claims both its triangles with
// (epoch << 32) | ~key through atomicMax: each triangle ends up held by the smallest-keyed flippable edge touching
// it this round, so the winners never share a triangle (the paper's flip MIS) whatever the thread order.
__device__ void flip_mark_item(const DeviceMesh& m, const u32 k) {
  const u32 e = m.work_in[k];
  u32 flag = GDMR_NONE;
  const u32 tw = m.e_twin(e);
  if (tw != GDMR_NONE && m.e_seg(e) == GDMR_NONE &&
      incircle(m.P(m.e_org(e)), m.P(m.e_dst(e)), m.P(m.e_apex(e)), m.P(m.e_apex(tw))) > 0) {
    const u32 key = min(e, tw);
    const u64 claim = (static_cast<u64>(m.pc.epoch) << 32) | static_cast<u64>(~key);
    atomicMax(&m.flip_claim[DeviceMesh::e_tri(e)], claim);
    atomicMax(&m.flip_claim[DeviceMesh::e_tri(tw)], claim);
    atomicAdd(&m.counters[GDMR_CNT_FLIPPABLE], 1u);
    flag = key;
  }
  m.work_flag[k] = flag;
}

// flip_apply.comp: an edge that holds the claims of both its triangles flips: diagonal (a, b) becomes (c, d).
// Duplicate queue entries of one edge: the first to stamp the edge flips, the others stand down. Until t is known
// to be held by this key and this entry is the one copy that goes on, another thread may be rewriting t (its
// neighbour slots may hold anything, even GDMR_NONE), so the twin is read only after both tests. The copy test
// stamps edge_claim, not tri_mark: a triangle stamped in tri_mark must really be rewritten (the link pass trusts
// its forward entries).
__device__ void flip_apply_item(const DeviceMesh& m, const u32 k) {
  const u32 key = m.work_flag[k];
  if (key == GDMR_NONE) return;
  const u32 t = DeviceMesh::e_tri(key);
  const u64 want = (static_cast<u64>(m.pc.epoch) << 32) | static_cast<u64>(~key);
  if (m.flip_claim[t] != want || atomicExch(&m.edge_claim[key], m.pc.epoch) == m.pc.epoch) {
    m.work_flag[k] = GDMR_NONE;
    return;
  }
  const u32 u_ref = m.e_twin(key);
  const u32 u = DeviceMesh::e_tri(u_ref);
  if (m.flip_claim[u] != want) {
    m.work_flag[k] = GDMR_NONE;
    return;
  }
  m.tri_mark[t] = m.pc.epoch;
  m.tri_mark[u] = m.pc.epoch;
  const u32 i = DeviceMesh::e_idx(key), j = DeviceMesh::e_idx(u_ref);
  const Tri o = read_rotated(m, t, i);  // (a, b, c)
  const Tri q = read_rotated(m, u, j);  // (b, a, d)
  set_tri(m, t, o.v2, o.v0, q.v2);      // (c, a, d)
  set_tri(m, u, q.v2, o.v1, o.v2);      // (d, b, c)
  set_edge_raw(m, GDMR_EDGE_REF(t, 0u), o.n2, o.s2);
  set_edge_raw(m, GDMR_EDGE_REF(t, 1u), q.n1, q.s1);
  set_edge_raw(m, GDMR_EDGE_REF(u, 0u), q.n2, q.s2);
  set_edge_raw(m, GDMR_EDGE_REF(u, 1u), o.n1, o.s1);
  link_inner(m, GDMR_EDGE_REF(t, 2u), GDMR_EDGE_REF(u, 2u), GDMR_NONE);
  m.forward[GDMR_EDGE_REF(t, (i + 1u) % 3u)] = GDMR_EDGE_REF(u, 1u);
  m.forward[GDMR_EDGE_REF(t, (i + 2u) % 3u)] = GDMR_EDGE_REF(t, 0u);
  m.forward[GDMR_EDGE_REF(u, (j + 1u) % 3u)] = GDMR_EDGE_REF(t, 1u);
  m.forward[GDMR_EDGE_REF(u, (j + 2u) % 3u)] = GDMR_EDGE_REF(u, 0u);
  atomicAdd(&m.counters[GDMR_CNT_FLIPS], 1u);
  m.work_flag[k] = t;  // flip_link needs the rewritten pair: t, and u across t's edge 2
}

// flip_link.comp: links the four outer edges of every flipped pair and queues them for the next round.
__device__ void flip_link_item(const DeviceMesh& m, const u32 k) {
  const u32 t = m.work_flag[k];
  if (t == GDMR_NONE) return;
  const u32 u = DeviceMesh::e_tri(m.tri_n[3u * t + 2u]);
  const u32 outer[4] = {GDMR_EDGE_REF(t, 0u), GDMR_EDGE_REF(t, 1u), GDMR_EDGE_REF(u, 0u), GDMR_EDGE_REF(u, 1u)};
  for (u32 e = 0u; e < 4u; ++e) {
    link_outer_edge(m, outer[e]);
    m.work_push(outer[e]);
  }
}

using KernelFn = void (*)(PassArgs);

// Device-side MIS (shaders/mis.glsl, mis_claim.comp, mis_check.comp; reference refine/mis.cpp ClaimMis).
__device__ inline u64 claim_key(const DeviceCandidate& c) {
  const double p = c.priority > 0.0 ? c.priority : 0.0;
  const u64 hi = static_cast<u64>(static_cast<u32>(__double2hiint(p)));
  const u64 split = c.kind == GDMR_CAND_SPLIT_SEGMENT ? 1ull : 0ull;
  return (split << 63) | (hi << 32) | static_cast<u64>(~c.source);
}

__device__ void mis_claim_item(const DeviceMesh& m, const u32 i) {
  const DeviceCandidate c = m.cands[i];
  const u64 key = claim_key(c);
  for (u32 k = 0; k < c.fp_count; ++k) atomicMax(&m.mis_claim[m.footprint[c.fp_begin + k]], key);
}

// Driven by the host, a winner is appended to the winners list; in the resident loop it marks its footprint's
// first triangle for the scan passes instead (mis_check.comp).
__device__ void mis_check_item(const DeviceMesh& m, const u32 i) {
  const DeviceCandidate c = m.cands[i];
  if (c.fp_count == 0u) return;
  const u64 key = claim_key(c);
  for (u32 k = 0; k < c.fp_count; ++k)
    if (m.mis_claim[m.footprint[c.fp_begin + k]] != key) return;
  const u32 w = atomicAdd(&m.counters[GDMR_CNT_MIS_WINNERS], 1u);
  if (m.pc.flags & GDMR_PF_RESIDENT) m.win_at[m.footprint[c.fp_begin]] = i + 1u;
  else const_cast<u32*>(m.winners)[w] = i;
}

// One thread per item over a grid-stride loop: launched by the host with ceil(n / 128) blocks, each thread takes
// one item as the GLSL invocation does; in the resident loop (n on the device) a bounded grid covers any n.
template <void (*Item)(const DeviceMesh&, u32)>
__global__ void __launch_bounds__(kBlock) per_item(const __grid_constant__ PassArgs args) {
  const DeviceMesh m(args);
  for (u32 t = thread_id(); t < m.n; t += gridDim.x * blockDim.x) Item(m, t);
}

// The resident loop's control and slot allocation (cuda_loop.cuh).
__global__ void loop_plan_kernel(const __grid_constant__ PassArgs args) {
  const DeviceMesh m(args);
  loop_plan(m, args.p.n);
}
__global__ void __launch_bounds__(kScanGroup) scan_reduce_kernel(const __grid_constant__ PassArgs args) {
  const DeviceMesh m(args);
  const u32 tiles = (m.n + GDMR_SCAN_TILE - 1u) / GDMR_SCAN_TILE;
  for (u32 tile = blockIdx.x; tile < tiles; tile += gridDim.x) scan_reduce_tile(m, tile);
}
__global__ void __launch_bounds__(kScanGroup) scan_tiles_kernel(const __grid_constant__ PassArgs args) {
  const DeviceMesh m(args);
  scan_tiles(m);
}
__global__ void __launch_bounds__(kScanGroup) scan_emit_kernel(const __grid_constant__ PassArgs args) {
  const DeviceMesh m(args);
  const u32 tiles = (m.n + GDMR_SCAN_TILE - 1u) / GDMR_SCAN_TILE;
  for (u32 tile = blockIdx.x; tile < tiles; tile += gridDim.x) scan_emit_tile(m, tile);
}

// ---- The resident loop of a small mesh in one launch of one block (BlockLoopArgs, cuda_pass.h) ----

// One pass over the whole of its slot's count by this block: what the pass's kernel does over its grid.
template <void (*Item)(const DeviceMesh&, u32)>
__device__ void block_items(const DeviceMesh& m) {
  for (u32 t = threadIdx.x; t < m.n; t += blockDim.x) Item(m, t);
}
__device__ void block_pass(Kernel k, const DeviceMesh& m) {
  const u32 tiles = (m.n + GDMR_SCAN_TILE - 1u) / GDMR_SCAN_TILE;
  switch (k) {
    case Kernel::kCensus:  // over whole warps, as census_kernel: every thread of a warp reaches the reduction
      for (u32 base = 0u; base < m.n; base += blockDim.x) census_item(m, base + threadIdx.x);
      break;
    case Kernel::kClassifySegments: block_items<classify_segments_item>(m); break;
    case Kernel::kClassifyTriangles: block_items<classify_triangles_item>(m); break;
    case Kernel::kInsert: block_items<insert_item>(m); break;
    case Kernel::kInsertLink: block_items<insert_link_item>(m); break;
    case Kernel::kFlipMark: block_items<flip_mark_item>(m); break;
    case Kernel::kFlipApply: block_items<flip_apply_item>(m); break;
    case Kernel::kFlipLink: block_items<flip_link_item>(m); break;
    case Kernel::kMisClaim: block_items<mis_claim_item>(m); break;
    case Kernel::kMisCheck: block_items<mis_check_item>(m); break;
    case Kernel::kLoopPlan:
      if (threadIdx.x == 0u) loop_plan(m, m.pc.n);
      break;
    // The scans: the block is one scan group (kBlockLoopThreads == kScanGroup), as their kernels' blocks are.
    case Kernel::kScanReduce:
      for (u32 tile = 0u; tile < tiles; ++tile) scan_reduce_tile(m, tile);
      break;
    case Kernel::kScanTiles: scan_tiles(m); break;
    case Kernel::kScanEmit:
      for (u32 tile = 0u; tile < tiles; ++tile) scan_emit_tile(m, tile);
      break;
    case Kernel::kCount: break;
  }
}

// Every step of every queued iteration, a block barrier after each: the barrier makes every write and atomic of
// the block before it visible to all its threads after it, as the end of a kernel does between launches. Two
// shortcuts, both exact: the flip rounds after an insert or a round that left no work are skipped (each would find
// an empty work list, and its plan step would write what is already there), and the loop stops after an iteration
// that left a halt (the launches after it would find the halt and do nothing). Every thread reads the state that
// decides either after a barrier, so all take it alike.
static_assert(kBlockLoopThreads == kScanGroup, "the one-launch loop's block is one scan group");
__global__ void __launch_bounds__(kBlockLoopThreads, 1) resident_block_kernel(const __grid_constant__ BlockLoopArgs b) {
  PassArgs a = b.a;
  const u32 flags = b.a.p.flags;
  const volatile u32* loop = static_cast<const u32*>(a.buf[GDMR_BUF_LOOP]);
  for (u32 i = 0u; i < b.iterations; ++i) {
    for (u32 k = 0u; k < b.steps; ++k) {
      const BlockLoopStep s = b.step[k];
      a.p.epoch = b.epoch_base + i * b.epochs + s.epoch;
      a.p.flags = s.swap ? (flags | GDMR_PF_SWAP_WORK) : flags;
      const Kernel kernel = static_cast<Kernel>(s.kernel);
      if (kernel == Kernel::kLoopPlan) a.p.n = s.arg;
      else a.p.base = s.arg;
      block_pass(kernel, DeviceMesh(a));
      __syncthreads();
      if (kernel == Kernel::kLoopPlan && (s.arg == GDMR_PLAN_INSERTED || s.arg == GDMR_PLAN_FLIPPED) &&
          loop[4u * GDMR_SLOT_WORK + 3u] == 0u)
        while (k + 1u < b.steps && !(b.step[k + 1u].kernel == static_cast<uint8_t>(Kernel::kLoopPlan) &&
                                     b.step[k + 1u].arg == GDMR_PLAN_END))
          ++k;  // on to PLAN_END
    }
    if (loop[GDMR_LOOP_HALT] != GDMR_HALT_NONE) break;
  }
}

KernelFn kernel_fn(Kernel k) {
  switch (k) {
    case Kernel::kCensus: return census_kernel;
    case Kernel::kClassifySegments: return per_item<classify_segments_item>;
    case Kernel::kClassifyTriangles: return per_item<classify_triangles_item>;
    case Kernel::kInsert: return per_item<insert_item>;
    case Kernel::kInsertLink: return per_item<insert_link_item>;
    case Kernel::kFlipMark: return per_item<flip_mark_item>;
    case Kernel::kFlipApply: return per_item<flip_apply_item>;
    case Kernel::kFlipLink: return per_item<flip_link_item>;
    case Kernel::kMisClaim: return per_item<mis_claim_item>;
    case Kernel::kMisCheck: return per_item<mis_check_item>;
    case Kernel::kLoopPlan: return loop_plan_kernel;
    case Kernel::kScanReduce: return scan_reduce_kernel;
    case Kernel::kScanTiles: return scan_tiles_kernel;
    case Kernel::kScanEmit: return scan_emit_kernel;
    case Kernel::kCount: break;
  }
  return nullptr;
}

// Threads per block of each kernel (the GLSL local sizes).
unsigned block_of(Kernel k) {
  switch (k) {
    case Kernel::kLoopPlan: return 1;
    case Kernel::kScanReduce:
    case Kernel::kScanTiles:
    case Kernel::kScanEmit: return kScanGroup;
    default: return kBlock;
  }
}

}  // namespace

const char* kernel_name(Kernel k) {
  static const char* const names[] = {"census",      "classify_segments", "classify_triangles", "insert",
                                      "insert_link", "flip_mark",         "flip_apply",         "flip_link",
                                      "mis_claim",   "mis_check",         "loop_plan",          "scan_reduce",
                                      "scan_tiles",  "scan_emit"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<size_t>(Kernel::kCount));
  const int i = static_cast<int>(k);
  return i >= 0 && i < static_cast<int>(Kernel::kCount) ? names[i] : "?";
}

cudaError_t launch(Kernel k, const PassArgs& args) {
  if (args.p.n == 0) return cudaSuccess;
  const unsigned block = block_of(k);
  return launch_grid(k, args, (args.p.n + block - 1) / block);
}

cudaError_t launch_grid(Kernel k, const PassArgs& args, unsigned blocks) {
  const KernelFn fn = kernel_fn(k);
  if (!fn) return cudaErrorInvalidValue;
  if (blocks == 0) return cudaSuccess;
  fn<<<blocks, block_of(k)>>>(args);
  return cudaGetLastError();
}

cudaError_t launch_resident_block(const BlockLoopArgs& args) {
  resident_block_kernel<<<1, kBlockLoopThreads>>>(args);
  return cudaGetLastError();
}

cudaError_t probe_kernels() {
  cudaFuncAttributes attr;
  for (int i = 0; i < static_cast<int>(Kernel::kCount); ++i) {
    const cudaError_t err = cudaFuncGetAttributes(&attr, reinterpret_cast<const void*>(kernel_fn(static_cast<Kernel>(i))));
    if (err != cudaSuccess) return err;
  }
  return cudaFuncGetAttributes(&attr, reinterpret_cast<const void*>(resident_block_kernel));
}

}  // namespace gdmr::cuda
