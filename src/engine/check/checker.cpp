// check_mesh: the order of the passes. Each responsibility is in its own file: topology_checks (sizes,
// orientation, links, marks, Delaunay), quality_checks (measures, angle and area bounds, expected area),
// conformity_checks (the input PSLG's segments and holes); check_context.h is what they share.
#include "check/checker.h"

#include <optional>

#include "check/check_context.h"
#include "check/conformity_checks.h"
#include "check/quality_checks.h"
#include "check/scaled_check.h"
#include "check/topology_checks.h"

namespace gdmr {

std::string CheckReport::summary() const {
  std::string s;
  for (const std::string& e : errors) s += e + "\n";
  if (num_errors > errors.size()) s += "... and " + std::to_string(num_errors - errors.size()) + " more\n";
  return s;
}

CheckReport check_mesh(const Mesh& m, const CheckOptions& opt) {
  if (std::optional<CheckReport> framed = check_mesh_in_frame(m, opt)) return *framed;  // coordinates far from 1
  CheckReport r;
  checks::CheckContext cx(m, opt, r);
  // The order is part of the report: messages come out pass by pass, as they always have.
  if (checks::check_sizes(cx)) {
    checks::QualityChecks quality(cx);
    checks::check_triangles(cx, quality);
    checks::check_edges(cx);
    checks::check_vertices(cx);
    if (opt.pslg) {
      checks::check_segment_table(cx);
      checks::check_segments_covered(cx);
      checks::check_holes(cx);
    }
  }
  r.ok = r.num_errors == 0;
  return r;
}

}  // namespace gdmr
