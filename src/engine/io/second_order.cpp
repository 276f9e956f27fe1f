#include "io/second_order.h"

namespace gdmr {

SecondOrderNodes second_order_nodes(const Mesh& m) {
  SecondOrderNodes so;
  so.first = m.num_vertices();
  const uint32_t nt = m.num_triangles();
  so.opposite.assign(3 * size_t(nt), GDMR_NONE);
  for (uint32_t t = 0; t < nt; ++t)
    for (uint32_t j = 0; j < 3; ++j) {
      if (so.opposite[3 * t + j] != GDMR_NONE) continue;  // made by the neighbour across this edge
      const uint32_t i = (j + 1) % 3;                       // the edge opposite corner j is edge (j+1)%3
      const uint32_t ref = GDMR_EDGE_REF(t, i);
      const Vec2 a = m.points[m.org(ref)], b = m.points[m.dst(ref)];
      const uint32_t node = so.first + static_cast<uint32_t>(so.points.size());
      so.points.push_back({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)});
      so.edge.push_back(ref);
      so.opposite[3 * t + j] = node;
      if (const uint32_t tw = m.twin(ref); tw != GDMR_NONE) {
        // In the neighbour the shared edge is edge k, opposite its corner (k+2)%3.
        const uint32_t u = GDMR_EDGE_TRI(tw), k = GDMR_EDGE_IDX(tw);
        so.opposite[3 * u + (k + 2) % 3] = node;
      }
    }
  return so;
}

std::vector<double> midpoint_attributes(const Mesh& m, const SecondOrderNodes& so,
                                        const std::vector<double>& vertex_attrs, int na) {
  std::vector<double> out(so.points.size() * size_t(na));
  for (size_t i = 0; i < so.points.size(); ++i) {
    const uint32_t a = m.org(so.edge[i]), b = m.dst(so.edge[i]);
    for (int j = 0; j < na; ++j)
      out[i * na + j] = 0.5 * (vertex_attrs[size_t(a) * na + j] + vertex_attrs[size_t(b) * na + j]);
  }
  return out;
}

}  // namespace gdmr
