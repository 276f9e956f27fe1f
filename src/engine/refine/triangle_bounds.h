// The area bound a triangle must meet, as classify-triangles applies it: the tightest of the global bound (-a),
// its region's bound (-a without a number) and the sizing field (--size-*); <= 0: none. Shared by the serial
// reference's classification and the coarsening (coarsen/coarsen.h), which must judge triangles alike.
#pragma once
#include <algorithm>

#include "../core/mesh.h"
#include "../core/refine_options.h"
#include "sizing_field.h"

namespace gdmr {

inline double triangle_area_bound(const RefineOptions& opt, const Mesh& m, uint32_t region, Vec2 a, Vec2 b, Vec2 c) {
  double amax = opt.max_area;
  if (opt.regional_areas && region != GDMR_NONE && m.regions[region].max_area > 0)
    amax = amax > 0 ? std::min(amax, m.regions[region].max_area) : m.regions[region].max_area;
  if (opt.sizing) {
    const double sz = sizing_area_bound(opt.sizing->data().data(), a, b, c);
    amax = amax > 0 ? std::min(amax, sz) : sz;
  }
  return amax;
}

}  // namespace gdmr
