// numpy <-> C++ for the gdmr module: input arrays of any array-like (lists, tuples, arrays of any numeric dtype)
// checked for shape and turned into a Pslg; result vectors handed to numpy without a copy.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

#include "api/mesh_arrays.h"
#include "api/pipeline.h"
#include "core/pslg.h"

namespace gdmr::python {

namespace py = pybind11;

// The arrays of gdmr.refine / gdmr.Mesher / gdmr.Input, any of them None except vertices. Shapes: vertices (n, 2),
// segments (s, 2) of integers, holes (h, 2), regions (k, 4) as x, y, attribute, max_area or (k, 3) without the
// area, vertex_markers (n,), segment_markers (s,), vertex_attributes (n, k) (interpolated at Steiner points).
// A wrong shape or dtype raises gdmr.InputError.
Pslg pslg_from_python(const py::object& vertices, const py::object& segments, const py::object& holes,
                      const py::object& regions, const py::object& segment_markers, const py::object& vertex_markers,
                      const py::object& vertex_attributes = py::none());

// An existing mesh to refine (gdmr.triangulate(d, 'r')): the arrays above (regions aside, which -r ignores) plus
// triangles (m, 3) of vertex ids, triangle_attributes (m,) and triangle_max_area (m,) (<= 0: no bound), any of
// the last two None, as a Mesher's source. A wrong shape or dtype, a length or an id that does not fit raises
// gdmr.InputError.
MeshSource existing_mesh_from_python(const py::object& vertices, const py::object& segments,
                                     const py::object& holes, const py::object& segment_markers,
                                     const py::object& vertex_markers, const py::object& vertex_attributes,
                                     const py::object& triangles, const py::object& triangle_attributes,
                                     const py::object& triangle_max_area);

// A Pslg's items as numpy arrays (dict keys as the arguments above), for gdmr.Input's properties.
py::dict pslg_to_python(const Pslg& p);

// Moves `v` into a numpy array of the given shape; numpy owns the memory from then on.
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), free_when_done);
}

// The mesh as gdmr.Result's arrays: vertices (n, 2) float64, triangles (m, 3) uint32, neighbours (m, 3) int32,
// segments (k, 2) uint32, segment_markers (k,) int32, vertex_markers (n,) int32, triangle_attributes (m,) float64,
// vertex_attributes (n, k) float64 (k = 0 when the input had none).
py::dict mesh_to_python(MeshArrays&& a);

}  // namespace gdmr::python
