// libFuzzer target: reader + validation + initial triangulation + refinement (serial reference) on small inputs,
// with caps so every run is short, then the coarsening (coarsen/coarsen.h) where refinement met the bound, the
// checker then holding the mesh to the bound too. A valid input must give a mesh the exact checker accepts; bad input must be
// refused with an InputError; a cap may stop refinement (LimitError or a cap stop reason). Anything else is a bug.
#include <cstdlib>

#include "check/checker.h"
#include "coarsen/coarsen.h"
#include "core/error.h"
#include "fuzz_common.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;  // small inputs only: each run refines
  const std::string path = gdmr::fuzz::scratch_file(data, size, ".poly");
  using namespace gdmr;
  try {
    Pslg p = read_pslg(path);
    if (p.points.size() > 200) return 0;
    std::vector<std::string> warnings;
    validate_pslg(p, warnings);
    InitialTriangulation init = triangulate(p, {});
    drop_segments(p, init.dropped_segments);  // segments outside the domain are dropped, as the CLI does
    RefineOptions opt;
    opt.quality = true;
    opt.min_angle_deg = 25;
    opt.max_steiner = 3000;
    opt.max_iterations = 300;
    auto backend = make_cpu_backend();
    Refiner r(*backend, init.mesh, opt);
    const bool met = meets_bounds(r.run());
    if (met) coarsen(init.mesh, opt);
    CheckOptions c;
    c.pslg = &p;
    c.expected_area = init.domain_area;
    c.rel_area_tol = 1e-6;
    if (met) {
      c.min_angle_deg = opt.min_angle_deg;
      c.small_angle_deg = opt.shell_angle_deg;
    }
    const CheckReport rep = check_mesh(init.mesh, c);
    if (!rep.ok) {
      std::fprintf(stderr, "checker rejected the mesh:\n%s\n", rep.summary().c_str());
      std::abort();
    }
  } catch (const InputError&) {
  } catch (const LimitError&) {
  }
  return 0;
}
