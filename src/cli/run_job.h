// One run of gdmr, start to finish, on the API's pipeline (api/pipeline.h, the stages gdmr::Mesher runs):
//   read and validate -> triangulate -> refine (when -q, -a, -D, --mean-quality or --size-*)
//   -> write the requested files -> optional check.
// The summary goes to `out` (stdout) and warnings and progress to `err` (stderr), both silenced by -Q.
#pragma once
#include <ostream>

#include "api/cli_options.h"

namespace gdmr {

// Refinement stopped before the requested bounds held (-S, --max-iterations, --gpu-memory, or points the bounds need
// that doubles cannot place) and --partial was not given: no mesh files are written.
inline constexpr int kExitStoppedEarly = 6;

// Returns the exit status: 0, 3 when --check finds the mesh wanting, or kExitStoppedEarly. Errors are thrown and
// mapped to exit statuses by main(): InputError (bad input file, unwritable output) -> 1, UsageError (including
// an unavailable backend) -> 2, anything else -> 4.
int run_job(const CliOptions& o, std::ostream& out, std::ostream& err);

}  // namespace gdmr
