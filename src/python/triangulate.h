// gdmr.triangulate(tri, opts): the `triangle` package's entry point (a dict in, Triangle's switch letters, a
// dict out with the same keys, shapes and dtypes), so a script switches by changing its import.
#pragma once
#include <pybind11/pybind11.h>

namespace gdmr::python {

void add_triangulate(pybind11::module_& m);

}  // namespace gdmr::python
