#include "refine/size_estimate.h"

#include <algorithm>
#include <cmath>

#include "core/geometry.h"
#include "refine/sizing_field.h"

namespace gdmr {

SizeEstimate estimate_refined_size(const Mesh& initial, const RefineOptions& opt) {
  double total = 0;
  bool bounded = initial.num_triangles() > 0;
  for (uint32_t t = 0; t < initial.num_triangles(); ++t) {
    const double area = 0.5 * std::fabs(area2(initial.points[initial.v(t, 0)], initial.points[initial.v(t, 1)],
                                              initial.points[initial.v(t, 2)]));
    double bound = opt.max_area > 0 ? opt.max_area : INFINITY;
    if (opt.regional_areas && initial.tri_region[t] < initial.regions.size()) {
      const double r = initial.regions[initial.tri_region[t]].max_area;
      if (r > 0) bound = std::min(bound, r);
    }
    if (opt.sizing) bound = std::min(bound, 0.433 * opt.sizing->min_h() * opt.sizing->min_h());  // equilateral
    bounded = bounded && std::isfinite(bound);
    total += std::isfinite(bound) ? std::max(1.0, 1.55 * area / bound) : 16.0;
  }
  return {static_cast<uint64_t>(std::min(total, 1e18)), bounded};
}

}  // namespace gdmr
