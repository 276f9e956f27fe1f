// The refinement backends the end-to-end suites run on. Every suite that refines is a value-parametrized test over
// test_backends(), and every backend it uses comes from make_test_backend(), so adding a backend to the list
// (when its build is enabled and a device is present) runs the whole suite on it with no other change.
#pragma once
#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "check/checker.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/backend.h"
#include "refine/driver.h"
#include "refine/sizing_field.h"
#include "triangulate/initial_triangulation.h"
#ifdef GDMR_HAVE_VULKAN
#include "vk_test_support.h"
#endif
#ifdef GDMR_HAVE_CUDA
#include "backends/cuda/cuda_backend.h"
#endif

namespace gdmr {

// Backends this build can run: the serial reference, and each GPU backend that is built (its tests skip, with the
// reason, on a machine without its device).
inline std::vector<std::string> test_backends() {
  std::vector<std::string> b = {"cpu"};
#ifdef GDMR_HAVE_VULKAN
  b.push_back("vulkan");
#endif
#ifdef GDMR_HAVE_CUDA
  b.push_back("cuda");
#endif
  return b;
}

#ifdef GDMR_HAVE_CUDA
// One CUDA backend per test process (nullptr without an NVIDIA GPU), reused like the Vulkan one.
// Never destroyed, like the shared Vulkan backend (vk_test_support.h says why).
inline Backend* shared_cuda_backend() {
  static Backend* backend = nullptr;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      backend = make_cuda_backend().release();
    } catch (const std::exception&) {
    }
  }
  return backend;
}
#endif

// A backend that is not ours to delete: the shared GPU backend is reused across tests (creating its pipelines
// costs seconds on lavapipe); Backend::load() resets it for every run.
struct BackendHandle {
  Backend* backend = nullptr;
  std::unique_ptr<Backend> owned;
  Backend* operator->() const { return backend; }
  Backend& operator*() const { return *backend; }
  explicit operator bool() const { return backend != nullptr; }
};

// The one place a test creates a backend. A GPU backend without its device skips the calling test; an unknown name
// is a test bug, so it throws.
inline BackendHandle make_test_backend(const std::string& name) {
  BackendHandle h;
  if (name == "cpu") {
    h.owned = make_cpu_backend();
    h.backend = h.owned.get();
    return h;
  }
#ifdef GDMR_HAVE_VULKAN
  if (name == "vulkan") {
    h.backend = shared_vulkan_backend();
    return h;
  }
#endif
#ifdef GDMR_HAVE_CUDA
  if (name == "cuda") {
    h.backend = shared_cuda_backend();
    return h;
  }
#endif
  throw std::invalid_argument("make_test_backend: unknown backend \"" + name + "\"");
}

// Skips the current test when `name` is a GPU backend this machine cannot run.
#define GDMR_SKIP_IF_UNAVAILABLE(name)                                                         \
  do {                                                                                          \
    if (!make_test_backend(name)) GTEST_SKIP() << "backend " << (name) << " has no usable device here"; \
  } while (0)

// gtest names the instantiations after the backend ("Assets/RefineAssets.Quality/cpu_airfoil").
inline std::string backend_param_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

// A shared asset (assets/NAME.poly), read and validated as the CLI does.
inline Pslg read_asset(const std::string& name) {
  Pslg p = read_pslg(std::string(GDMR_ASSETS_DIR) + "/" + name + ".poly");
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  return p;
}

// Refines `mesh` in place on the named backend and returns the report (the backend lives only for this call:
// Refiner::run fetches the result into `mesh` before returning).
inline RefineReport refine_on(const std::string& backend_name, Mesh& mesh, const RefineOptions& opt) {
  BackendHandle backend = make_test_backend(backend_name);
  if (!backend) throw std::runtime_error("backend " + backend_name + " has no usable device here");
  Refiner refiner(*backend, mesh, opt);
  return refiner.run();
}

// What a converged refinement must satisfy, for the checker: the input's segments and holes respected, the area of
// the domain kept, Delaunay, and the angle and area bounds asked for (small-input-angle exemptions allowed,
// counted). Conforming Delaunay too where encroachment is by diametral circles: at convergence no subsegment is
// encroached, so every one of them is locally Delaunay. With -q's diametral lenses a vertex may sit inside a
// subsegment's circle but outside its lens, so the mesh is constrained Delaunay, as Triangle's is.
inline CheckOptions converged_checks(const Pslg& pslg, const InitialTriangulation& init, const RefineOptions& opt) {
  CheckOptions c;
  c.pslg = &pslg;
  c.delaunay = true;
  c.conforming = opt.no_boundary_steiner == 0 && !(opt.quality && opt.diametral_lenses);
  c.expected_area = init.domain_area;
  if (opt.quality) c.min_angle_deg = opt.min_angle_deg;
  c.small_angle_deg = opt.shell_angle_deg;
  c.max_area = opt.max_area;
  c.regional_areas = opt.regional_areas;
  c.sizing = opt.sizing.get();
  return c;
}

}  // namespace gdmr
