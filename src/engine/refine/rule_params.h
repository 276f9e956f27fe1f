// The numbers the refinement rules (core/rules_math.h) take, formed once from the options on the host and handed
// unchanged to every backend (the serial reference's members, the Vulkan push constants, the CUDA pass
// parameters), so no backend rounds its own copy differently.
#pragma once
#include <cmath>

#include "../core/refine_options.h"

namespace gdmr {

struct RuleParams {
  double ratio_bound2 = INFINITY;  // squared radius-edge bound 1 / (4 sin^2 theta); +inf without -q
  double off_constant = 0;         // steiner_point's off: 0.475 cot(theta / 2) with off-centres, 0: circumcentres
  double lens = 0;                 // encroaches' lens: cos^2(2 theta) with diametral lenses, 0: diametral circles
  bool graded = false;             // RefineOptions::graded(): shortest edge first, footprints spaced (GDMR_PF_GRADED)
  bool star_search = false;        // rules_math.h's star search for poor triangles' points (GDMR_PF_STAR_SEARCH)
};


inline RuleParams rule_params(const RefineOptions& opt) {
  RuleParams r;
  if (!opt.quality) return r;  // no angle bound: circumcentres (area refinement) and diametral circles
  r.graded = opt.graded();
  const double theta = opt.min_angle_deg * M_PI / 180.0;
  const double s = std::sin(theta);
  r.ratio_bound2 = 1.0 / (4.0 * s * s);
  // Triangle 1.6's constant: 0.475 rather than 0.5 cot(theta / 2) puts the off-centre a little nearer the edge than
  // the point that would make the new triangle's angle exactly theta, so rounding never leaves it poor.
  const double c = std::cos(theta);
  if (opt.off_centres && c < 1.0) r.off_constant = 0.475 * std::sqrt((1.0 + c) / (1.0 - c));
  r.star_search = opt.star_search_on();
  if (opt.diametral_lenses) {
    const double k = 2.0 * c * c - 1.0;  // cos(2 theta)
    r.lens = k * k;
  }
  return r;
}

}  // namespace gdmr
