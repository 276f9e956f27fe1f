// Refinement from Python that Ctrl-C can stop: without this the GIL is released for the whole run and
// KeyboardInterrupt only arrives when it ends.
#pragma once
#include <pybind11/pybind11.h>

#include <exception>
#include <functional>

#include "api/mesher.h"

namespace gdmr::python {

namespace py = pybind11;

// Runs `m` to the end with the GIL released. After every iteration it takes the GIL, runs Python's signal
// handlers (Ctrl-C: KeyboardInterrupt within one iteration) and then `observer` (return false to stop). An
// exception from either stops refinement and is raised here, with the GIL held.
inline void run_interruptible(Mesher& m, const std::function<bool(const IterationStats&)>& observer) {
  std::exception_ptr failure;
  {
    py::gil_scoped_release nogil;
    m.run([&](const IterationStats& it) {
      py::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        return observer(it);
      } catch (...) {
        failure = std::current_exception();
        return false;
      }
    });
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace gdmr::python
