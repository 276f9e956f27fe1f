// How many triangles a refinement will make, estimated from the initial mesh and the bounds before it starts:
// `auto` chooses its backend by it (api/backend_select.h), and the GPU hosts size their buffers by it up front
// (refine/gpu_resident_host.h reserve_resident), so an area-bounded run of hundreds of millions of triangles
// allocates its arrays about once instead of growing them a dozen times.
#pragma once
#include <cstdint>

#include "../core/mesh.h"
#include "../core/refine_options.h"

namespace gdmr {

struct SizeEstimate {
  uint64_t triangles = 0;
  // Every initial triangle lies under an area bound (global -a, regional -a or the sizing field), so the count
  // follows the domain's area and is good to a few percent; otherwise it is a guess (quality-only meshes grow with
  // their features, not their area).
  bool area_bounded = false;
};

// About 1.55 triangles per area bound of domain (Lake Superior -q30 with -a from 1 to 0.0079: 1.53-1.54; the
// H100 runs' -a0.00115 .. 0.000493, 109M-254M triangles: within 2%), per triangle of the initial mesh under its
// own bound; a triangle under no area bound counts as 16.
SizeEstimate estimate_refined_size(const Mesh& initial, const RefineOptions& opt);

}  // namespace gdmr
