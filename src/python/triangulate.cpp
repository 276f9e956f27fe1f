#include "triangulate.h"

#include <pybind11/numpy.h>

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "api/gdmr.h"
#include "api/triangle_switches.h"
#include "interrupt.h"
#include "io/boundary_markers.h"
#include "io/second_order.h"
#include "numpy_arrays.h"

namespace gdmr::python {

namespace {

// The keys of the `triangle` package's dicts. Output-only ones are accepted in the input (scripts pass a result
// back in) and ignored, as that package does; triangles and triangle_attributes are the mesh to refine with r.
const std::set<std::string> kInputKeys = {"vertices", "vertex_markers", "vertex_attributes", "segments",
                                          "segment_markers", "holes", "regions", "triangle_max_area"};
const std::set<std::string> kOutputKeys = {"triangles", "triangle_attributes", "neighbors", "edges", "edge_markers"};

py::object item(const py::dict& d, const char* key) {
  return d.contains(key) ? py::reinterpret_borrow<py::object>(d[key]) : py::object(py::none());
}

// Markers may come as (n,) or as the `triangle` package's (n, 1).
py::object flat(const py::object& o) {
  if (o.is_none()) return o;
  return py::module_::import("numpy").attr("asarray")(o).attr("reshape")(-1);
}

template <class T>
py::array_t<T> column(std::vector<T>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return to_numpy(std::move(v), {n, 1});
}

py::dict triangulate(const py::dict& tri, const std::string& opts) {
  TriangleSwitches sw;
  parse_triangle_switches(opts, opts, sw);
  const bool r = sw.refine_mesh;
  if (r) sw.convex_hull = false;  // as the gdmr program's -rc notes: the mesh's own boundary is kept
  for (const auto& [k, _] : tri) {
    const std::string key = py::str(k);
    if (key == "triangle_max_area" && !r)
      throw OptionError("triangle_max_area: per-triangle area bounds are for refining the mesh in 'triangles': "
                        "add r (and a without a number) to the switches");
    if (!kInputKeys.count(key) && !kOutputKeys.count(key))
      throw py::key_error("gdmr.triangulate: unknown key '" + key + "' (the triangle package's keys: vertices, "
                          "vertex_markers, vertex_attributes, segments, segment_markers, holes, regions; with r "
                          "also triangles, triangle_attributes, triangle_max_area)");
  }
  if (!tri.contains("vertices")) throw py::key_error("gdmr.triangulate: the input needs 'vertices'");
  if (r && !tri.contains("triangles"))
    throw py::key_error("gdmr.triangulate: r refines the mesh in 'triangles', which the input lacks");
  // Triangle reads the per-triangle bounds (its .area file) only for r with a bare a, and ignores them otherwise.
  const bool per_triangle = r && sw.regional_areas;
  if (per_triangle && item(tri, "triangle_max_area").is_none())
    throw OptionError("a without a number: with r it bounds each triangle by 'triangle_max_area', which the input "
                      "lacks (a<area> bounds them all alike)");
  // Without -p Triangle triangulates the vertices alone, as for a .node file; with r the mesh's boundary edges
  // alone are its segments.
  const bool p = sw.pslg;
  const py::object segments = p ? item(tri, "segments") : py::none();
  const py::object holes = p && !sw.ignore_holes ? item(tri, "holes") : py::none();
  const py::object segment_markers = p ? flat(item(tri, "segment_markers")) : py::none();
  MeshSource source;
  bool carries_triangle_attributes = sw.region_attributes && p;
  if (r) {
    source = existing_mesh_from_python(item(tri, "vertices"), segments, holes, segment_markers,
                                       flat(item(tri, "vertex_markers")), item(tri, "vertex_attributes"),
                                       item(tri, "triangles"), flat(item(tri, "triangle_attributes")),
                                       per_triangle ? flat(item(tri, "triangle_max_area")) : py::none());
    // As the gdmr program's -r writes the .ele's attributes on: the refined triangles carry the input's.
    carries_triangle_attributes = source.existing_parts->info.num_triangle_attrs > 0;
  } else {
    source = MeshSource::from_pslg(pslg_from_python(item(tri, "vertices"), segments, holes,
                                                    p ? item(tri, "regions") : py::none(), segment_markers,
                                                    flat(item(tri, "vertex_markers")), item(tri, "vertex_attributes")));
  }
  MeshOptions opt = mesh_options(sw);
  Mesher m = [&] {
    py::gil_scoped_release nogil;
    return Mesher(std::move(source), opt);
  }();
  if (opt.refines()) run_interruptible(m, [](const IterationStats&) { return true; });
  const Mesh& mesh = m.mesh();
  MeshArrays a = m.arrays();
  const size_t nv = a.num_vertices(), nt = a.num_triangles();
  const int na = a.num_vertex_attributes;

  // -j: only vertices a triangle uses, renumbered in order; then -o2's midpoints after them.
  std::vector<int32_t> id(nv, -1);
  int32_t next = 0;
  std::vector<char> used(nv, !sw.jettison);
  for (uint32_t v : a.triangles) used[v] = 1;
  for (size_t v = 0; v < nv; ++v)
    if (used[v]) id[v] = next++;
  const SecondOrderNodes so = sw.second_order ? second_order_nodes(mesh) : SecondOrderNodes{};
  const size_t nodes = size_t(next) + so.points.size();

  std::vector<double> xy, attrs;
  std::vector<int32_t> vm;
  xy.reserve(2 * nodes);
  for (size_t v = 0; v < nv; ++v) {
    if (id[v] < 0) continue;
    xy.insert(xy.end(), {a.vertices[2 * v], a.vertices[2 * v + 1]});
    vm.push_back(a.vertex_markers[v]);
    for (int j = 0; j < na; ++j) attrs.push_back(a.vertex_attributes[v * na + j]);
  }
  const std::vector<double> mid = na > 0 ? midpoint_attributes(mesh, so, a.vertex_attributes, na) : std::vector<double>();
  for (size_t i = 0; i < so.points.size(); ++i) {
    xy.insert(xy.end(), {so.points[i].x, so.points[i].y});
    vm.push_back(edge_marker(mesh, so.edge[i]));
    for (int j = 0; j < na; ++j) attrs.push_back(mid[i * na + j]);
  }
  auto node_id = [&](uint32_t n) { return n < nv ? id[n] : int32_t(next + (n - so.first)); };
  const int per = sw.second_order ? 6 : 3;
  std::vector<int32_t> tris;
  tris.reserve(per * nt);
  for (size_t t = 0; t < nt; ++t) {
    for (int i = 0; i < 3; ++i) tris.push_back(node_id(a.triangles[3 * t + i]));
    if (sw.second_order)
      for (int j = 0; j < 3; ++j) tris.push_back(node_id(so.opposite[3 * t + j]));
  }

  py::dict out;
  const auto n = static_cast<py::ssize_t>(nodes);
  out["vertices"] = to_numpy(std::move(xy), {n, 2});
  if (!sw.no_boundary_markers) out["vertex_markers"] = column(std::move(vm));
  if (na > 0) out["vertex_attributes"] = to_numpy(std::move(attrs), {n, na});
  out["triangles"] = to_numpy(std::move(tris), {static_cast<py::ssize_t>(nt), per});
  if (carries_triangle_attributes) out["triangle_attributes"] = column(std::move(a.triangle_attributes));
  if (p || sw.convex_hull) {
    std::vector<int32_t> segs;
    for (uint32_t v : a.segments) segs.push_back(id[v]);
    out["segments"] = to_numpy(std::move(segs), {static_cast<py::ssize_t>(a.num_segments()), 2});
    if (!sw.no_boundary_markers)
      out["segment_markers"] = column(std::vector<int32_t>(a.segment_markers.begin(), a.segment_markers.end()));
    for (const char* key : {"holes", "regions"})
      if (tri.contains(key)) out[key] = tri[key];
  }
  if (sw.neighbours) out["neighbors"] = to_numpy(std::move(a.neighbours), {static_cast<py::ssize_t>(nt), 3});
  if (sw.edges) {
    // Every edge once (from the lower-numbered triangle, or the only one), with Triangle's edge marker.
    std::vector<int32_t> edges, markers;
    for (uint32_t t = 0; t < nt; ++t)
      for (uint32_t i = 0; i < 3; ++i) {
        const uint32_t tw = mesh.twin(GDMR_EDGE_REF(t, i));
        if (tw != GDMR_NONE && GDMR_EDGE_TRI(tw) < t) continue;
        edges.insert(edges.end(), {id[mesh.v(t, i)], id[mesh.v(t, (i + 1) % 3)]});
        markers.push_back(edge_marker(mesh, GDMR_EDGE_REF(t, i)));
      }
    const auto ne = static_cast<py::ssize_t>(markers.size());
    out["edges"] = to_numpy(std::move(edges), {ne, 2});
    if (!sw.no_boundary_markers) out["edge_markers"] = column(std::move(markers));
  }
  return out;
}

const char* kDoc = R"(triangulate(tri, opts='') -> dict: the `triangle` package's call, so `import gdmr as triangle` works.

tri: a dict with 'vertices' (n, 2) and optionally 'vertex_markers' (n, 1), 'vertex_attributes' (n, k),
'segments' (s, 2), 'segment_markers' (s, 1), 'holes' (h, 2), 'regions' (r, 4: x, y, attribute, max_area).
With r, the mesh to refine further: also 'triangles' (m, 3) int, optionally 'triangle_attributes' (m, 1) and
'triangle_max_area' (m,) (one bound per triangle, <= 0: none, applied by a bare a as Triangle's .area file; a<area>
bounds every triangle); with p its segments (each an edge of the mesh) are kept, without p the mesh's boundary
edges are; regions are ignored and holes not carved again, as Triangle does.
opts: Triangle's switch letters without the dash, e.g. 'pq30a0.1': p r q[deg] a[area] A c D Y YY S[n] e n j B O o2
X (i F l z Q V C N E P I are accepted and change nothing here). Not supported: u, v, g, s, w, W: gdmr.OptionError
says so.
Returns: 'vertices' (n, 2) float64, 'vertex_markers' (n, 1) int32 (Triangle's rules; not with B),
'vertex_attributes' (n, k) float64 (interpolated at Steiner points), 'triangles' (m, 3) int32 ((m, 6) with o2:
corners, then the midpoints opposite them), with p: 'segments' (k, 2) int32 and 'segment_markers' (k, 1) int32,
with A (or r and input triangle_attributes): 'triangle_attributes' (m, 1), with n: 'neighbors' (m, 3) int32
(-1: none), with e: 'edges' (e, 2) int32 and 'edge_markers' (e, 1) int32; 'holes' and 'regions' are passed
through. Indices count from 0. Bad arrays (a wrong shape or length, an id that is no vertex) raise
gdmr.InputError, a ValueError. Ctrl-C raises KeyboardInterrupt within one refinement iteration.)";

}  // namespace

void add_triangulate(py::module_& m) {
  m.def("triangulate", &triangulate, py::arg("tri"), py::arg("opts") = "", kDoc);
}

}  // namespace gdmr::python
