#include "numpy_arrays.h"

#include <string>

#include "api/input.h"
#include "core/error.h"

namespace gdmr::python {

namespace {

[[noreturn]] void bad(const std::string& msg) { input_error(SourceLine{}, msg); }

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array as_array(const py::object& o) { return py::module_::import("numpy").attr("asarray")(o); }

// A table of `min_cols`..`max_cols` columns (or, with max_cols 0, a vector) as a C-ordered copy of type T. An empty
// sequence is a table of no rows whatever its dtype (np.asarray([]) is float64).
template <class T>
std::vector<T> table(const py::object& o, const char* name, py::ssize_t min_cols, py::ssize_t max_cols,
                     const char* layout, py::ssize_t* cols_out = nullptr) {
  if (o.is_none()) return {};
  py::array a = as_array(o);
  if (a.size() == 0) return {};
  const bool vector = max_cols == 0;
  const bool shape_ok = vector ? a.ndim() == 1 : a.ndim() == 2 && a.shape(1) >= min_cols && a.shape(1) <= max_cols;
  if (!shape_ok) bad(std::string(name) + " must be " + layout + ", got shape " + shape_text(a));
  const char kind = a.dtype().kind();
  if constexpr (std::is_integral_v<T>) {
    if (kind != 'i' && kind != 'u')
      bad(std::string(name) + " must hold integers, got dtype " + std::string(py::str(a.dtype())));
  } else {
    if (kind != 'f' && kind != 'i' && kind != 'u')
      bad(std::string(name) + " must hold numbers, got dtype " + std::string(py::str(a.dtype())));
  }
  if (cols_out) *cols_out = vector ? 1 : a.shape(1);
  auto c = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  return std::vector<T>(c.data(), c.data() + c.size());
}

// The PSLG's arrays as owned vectors, and the PslgArrays view of them that api/input.h takes.
struct PslgVectors {
  std::vector<double> v, h, r, va;
  std::vector<int64_t> s;
  std::vector<int> sm, vm;
  py::ssize_t na = 0;

  PslgArrays arrays() const {
    PslgArrays a;
    a.vertices = v;
    a.segments = s;
    a.holes = h;
    a.regions = r;
    a.segment_markers = sm;
    a.vertex_markers = vm;
    a.vertex_attributes = va;
    a.num_vertex_attributes = va.empty() ? 0 : static_cast<int>(na);
    return a;
  }
};

PslgVectors pslg_vectors(const py::object& vertices, const py::object& segments, const py::object& holes,
                         const py::object& regions, const py::object& segment_markers,
                         const py::object& vertex_markers, const py::object& vertex_attributes) {
  PslgVectors p;
  p.v = table<double>(vertices, "vertices", 2, 2, "an (n, 2) array of x, y");
  p.s = table<int64_t>(segments, "segments", 2, 2, "an (s, 2) array of vertex ids");
  p.h = table<double>(holes, "holes", 2, 2, "an (h, 2) array of x, y");
  py::ssize_t region_cols = 4;
  p.r = table<double>(regions, "regions", 3, 4,
                      "a (k, 4) array of x, y, attribute, max_area, or (k, 3) without max_area", &region_cols);
  if (region_cols == 3) {  // no area column: no area bound in any region
    std::vector<double> r4;
    for (size_t i = 0; i + 2 < p.r.size(); i += 3) r4.insert(r4.end(), {p.r[i], p.r[i + 1], p.r[i + 2], -1.0});
    p.r = std::move(r4);
  }
  p.sm = table<int>(segment_markers, "segment_markers", 0, 0, "a vector, one per segment");
  p.vm = table<int>(vertex_markers, "vertex_markers", 0, 0, "a vector, one per vertex");
  p.va = table<double>(vertex_attributes, "vertex_attributes", 1, 1 << 20, "an (n, k) array, k attributes per vertex",
                       &p.na);
  return p;
}

}  // namespace

Pslg pslg_from_python(const py::object& vertices, const py::object& segments, const py::object& holes,
                      const py::object& regions, const py::object& segment_markers, const py::object& vertex_markers,
                      const py::object& vertex_attributes) {
  return pslg_from_arrays(
      pslg_vectors(vertices, segments, holes, regions, segment_markers, vertex_markers, vertex_attributes).arrays());
}

MeshSource existing_mesh_from_python(const py::object& vertices, const py::object& segments, const py::object& holes,
                                     const py::object& segment_markers, const py::object& vertex_markers,
                                     const py::object& vertex_attributes, const py::object& triangles,
                                     const py::object& triangle_attributes, const py::object& triangle_max_area) {
  const PslgVectors p =
      pslg_vectors(vertices, segments, holes, py::none(), segment_markers, vertex_markers, vertex_attributes);
  const std::vector<int64_t> t = table<int64_t>(triangles, "triangles", 3, 3, "an (m, 3) array of vertex ids");
  const char* per_triangle = "a vector, one per triangle";
  const std::vector<double> ta = table<double>(triangle_attributes, "triangle_attributes", 0, 0, per_triangle);
  const std::vector<double> area = table<double>(triangle_max_area, "triangle_max_area", 0, 0, per_triangle);
  ExistingMeshArrays a;
  a.pslg = p.arrays();
  a.triangles = t;
  a.triangle_attributes = ta;
  a.triangle_max_area = area;
  return MeshSource::from_existing_mesh(existing_mesh_from_arrays(a));
}

py::dict pslg_to_python(const Pslg& p) {
  std::vector<double> v, h, r;
  for (const Vec2& q : p.points) v.insert(v.end(), {q.x, q.y});
  for (const Hole& q : p.holes) h.insert(h.end(), {q.p.x, q.p.y});
  for (const Region& q : p.regions) r.insert(r.end(), {q.p.x, q.p.y, q.attribute, q.max_area});
  std::vector<int64_t> s;
  std::vector<int32_t> sm;
  for (const Segment& q : p.segments) {
    s.insert(s.end(), {q.a, q.b});
    sm.push_back(q.marker);
  }
  std::vector<int32_t> vm(p.point_markers.begin(), p.point_markers.end());
  vm.resize(p.points.size(), 0);
  const auto n = static_cast<py::ssize_t>(p.points.size()), ns = static_cast<py::ssize_t>(p.segments.size());
  py::dict d;
  d["vertices"] = to_numpy(std::move(v), {n, 2});
  d["segments"] = to_numpy(std::move(s), {ns, 2});
  d["holes"] = to_numpy(std::move(h), {static_cast<py::ssize_t>(p.holes.size()), 2});
  d["regions"] = to_numpy(std::move(r), {static_cast<py::ssize_t>(p.regions.size()), 4});
  d["segment_markers"] = to_numpy(std::move(sm), {ns});
  d["vertex_markers"] = to_numpy(std::move(vm), {n});
  return d;
}

py::dict mesh_to_python(MeshArrays&& a) {
  const auto nv = static_cast<py::ssize_t>(a.num_vertices()), nt = static_cast<py::ssize_t>(a.num_triangles()),
             ns = static_cast<py::ssize_t>(a.num_segments());
  std::vector<int32_t> vm(a.vertex_markers.begin(), a.vertex_markers.end());
  std::vector<int32_t> sm(a.segment_markers.begin(), a.segment_markers.end());
  py::dict d;
  d["vertices"] = to_numpy(std::move(a.vertices), {nv, 2});
  d["triangles"] = to_numpy(std::move(a.triangles), {nt, 3});
  d["neighbours"] = to_numpy(std::move(a.neighbours), {nt, 3});
  d["segments"] = to_numpy(std::move(a.segments), {ns, 2});
  d["segment_markers"] = to_numpy(std::move(sm), {ns});
  d["vertex_markers"] = to_numpy(std::move(vm), {nv});
  d["triangle_attributes"] = to_numpy(std::move(a.triangle_attributes), {nt});
  d["vertex_attributes"] = to_numpy(std::move(a.vertex_attributes), {nv, a.num_vertex_attributes});
  d["num_input_vertices"] = a.num_input_vertices;
  return d;
}

}  // namespace gdmr::python
