#include "core/adjacency.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gdmr {
namespace {

// One directed edge, filed under its origin vertex.
struct OutEdge {
  uint32_t dst;
  uint32_t ref;  // GDMR_EDGE_REF of the edge
};

std::string edge_name(const Mesh& m, uint32_t ref) {
  return "edge " + std::to_string(GDMR_EDGE_IDX(ref)) + " of triangle " + std::to_string(GDMR_EDGE_TRI(ref)) +
         " (" + std::to_string(m.org(ref)) + " -> " + std::to_string(m.dst(ref)) + ")";
}

}  // namespace

void link_neighbours(Mesh& m) {
  if (m.tri_v.size() % 3 != 0) throw std::runtime_error("link_neighbours: tri_v size is not a multiple of 3");
  const uint32_t nt = m.num_triangles();
  if (m.tri_v.size() / 3 > GDMR_MAX_TRIANGLES)
    throw std::runtime_error("link_neighbours: too many triangles for an edge reference");
  const uint32_t nv = m.num_vertices();

  for (uint32_t t = 0; t < nt; ++t) {
    const uint32_t a = m.tri_v[3 * t], b = m.tri_v[3 * t + 1], c = m.tri_v[3 * t + 2];
    if (a >= nv || b >= nv || c >= nv)
      throw std::runtime_error("link_neighbours: triangle " + std::to_string(t) + " has a vertex id >= " +
                               std::to_string(nv));
    if (a == b || b == c || c == a)
      throw std::runtime_error("link_neighbours: triangle " + std::to_string(t) + " repeats a vertex");
  }

  // Bucket the directed edges by origin (counting sort: CSR offsets), so the twin of a -> b is found among the
  // few out-edges of b instead of in a global hash table.
  std::vector<uint32_t> start(static_cast<size_t>(nv) + 1, 0);
  for (uint32_t v : m.tri_v) ++start[v + 1];
  for (uint32_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<OutEdge> out(m.tri_v.size());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (uint32_t t = 0; t < nt; ++t)
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t a = m.tri_v[3 * t + i], b = m.tri_v[3 * t + (i + 1) % 3];
        out[fill[a]++] = {b, GDMR_EDGE_REF(t, i)};
      }
  }
  // Sorting each bucket by destination makes a duplicate directed edge adjacent and lets the twin lookup use a
  // binary search, which keeps high-degree vertices (fans) from going quadratic.
  for (uint32_t v = 0; v < nv; ++v) {
    auto* b = out.data() + start[v];
    auto* e = out.data() + start[v + 1];
    std::sort(b, e, [](const OutEdge& x, const OutEdge& y) { return x.dst < y.dst; });
    for (auto* p = b; p + 1 < e; ++p)
      if (p->dst == (p + 1)->dst)
        throw std::runtime_error("link_neighbours: non-manifold or inconsistently oriented mesh: " +
                                 edge_name(m, p->ref) + " and " + edge_name(m, (p + 1)->ref) +
                                 " are the same directed edge");
  }

  m.tri_n.assign(m.tri_v.size(), GDMR_NONE);
  for (uint32_t a = 0; a < nv; ++a) {
    for (uint32_t k = start[a]; k < start[a + 1]; ++k) {
      const uint32_t b = out[k].dst;
      if (b < a) continue;  // each undirected edge is linked once, from its smaller endpoint
      const auto* lo = out.data() + start[b];
      const auto* hi = out.data() + start[b + 1];
      const auto* it = std::lower_bound(lo, hi, a, [](const OutEdge& x, uint32_t d) { return x.dst < d; });
      if (it == hi || it->dst != a) continue;  // boundary edge
      m.tri_n[3 * GDMR_EDGE_TRI(out[k].ref) + GDMR_EDGE_IDX(out[k].ref)] = it->ref;
      m.tri_n[3 * GDMR_EDGE_TRI(it->ref) + GDMR_EDGE_IDX(it->ref)] = out[k].ref;
    }
  }
}

}  // namespace gdmr
