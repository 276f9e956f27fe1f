// The paper's benchmark: its six domains with its own figures (Tables 1 and 2), and the stop criteria
// bench_paper_table refines them under. Data only, so the table and the criteria are read in one place.
#pragma once
#include <string>

#include "core/refine_options.h"

namespace gdmr::bench {

struct PaperDomain {
  const char* file;  // assets/<file>.poly (stand-ins with the paper's initial triangle counts)
  const char* name;  // the paper's name
  // The paper's figures, shells off (Table 1) and on (Table 2), for side-by-side reading only: final triangles,
  // serial ms (2.4 GHz CPU), GPU ms (Tesla C2070), and the initial triangulation's count and mean quality.
  int paper_final_off, paper_final_on;
  double paper_ms_off, paper_ms_on;
  double paper_gpu_ms_off, paper_gpu_ms_on;
  double paper_initial_quality;
  int paper_initial_triangles;
};

// In the order of the paper's tables.
constexpr PaperDomain kPaperDomains[] = {
    {"plate_with_hole", "Plate with Hole", 4847, 3560, 6550, 2850, 24.096, 3.41, 0.415, 12},
    {"airfoil", "Airfoil", 22690, 20165, 145800, 99825, 15.025, 12.287, 0.0824, 65},
    {"africa_coarse", "Africa", 2097, 286, 674, 25, 1.574, 0.552, 0.4251, 54},
    {"guitar", "Guitar", 350, 253, 25, 12, 0.374, 0.188, 0.5905, 152},
    {"key", "Key", 460, 3459, 37, 2025, 0.736, 2.034, 0.5608, 55},
    {"lake_superior_coarse", "Lake Superior", 7734, 8786, 9700, 12013, 1.621, 1.965, 0.3405, 322},
};

// The stop criteria (the CSV's `stop` column):
//   paper   the paper's "no poor triangle left, or average quality 0.8": poor = smallest angle below 20.7 degrees
//           (the paper gives no angle; 20.7 is Ruppert's classic guarantee and CGAL's default), average quality =
//           mean of TriangleShape::quality = 4 sqrt(3) A / sum l^2 (the paper defines no measure either);
//   q30     Triangle's -q30, no mean-quality stop, no area bound;
//   q30_1m  -q30 with an area bound scaled to the domain so that each domain gives about a million triangles
//           (where a GPU has enough work per round to show).
enum class PaperStop { kPaper, kQ30, kQ30Million };

inline const char* stop_name(PaperStop s) {
  switch (s) {
    case PaperStop::kPaper: return "paper";
    case PaperStop::kQ30: return "q30";
    case PaperStop::kQ30Million: return "q30_1m";
  }
  return "?";
}

// Measured on the six domains: a -q30 mesh under an area bound `a` holds about 1.5 x domain_area / a triangles
// (its triangles average two thirds of the bound, and at a million triangles the few extra ones along the
// boundary no longer count): 1.5 gave 1.021M-1.024M triangles on every domain, shells on or off, for a target
// of 1M. The bound for a wanted count follows from it.
constexpr double kTrianglesPerBoundArea = 1.5;

inline double area_bound_for(double domain_area, double target_triangles) {
  return kTrianglesPerBoundArea * domain_area / target_triangles;
}

inline RefineOptions paper_options(PaperStop stop, bool shells, double max_area) {
  RefineOptions o;
  o.quality = true;
  o.concentric_shells = shells;
  // The paper's rule: plain circumcentres, encroachment by diametral circles, worst triangles first (gdmr's
  // defaults are Triangle's off-centres, lenses and shortest-edge-first order; docs/PAPER.md says so).
  o.off_centres = false;
  o.diametral_lenses = false;
  o.graded_order = false;  // and the paper's order: the worst triangles first
  if (stop == PaperStop::kPaper) {
    o.min_angle_deg = 20.7;
    o.mean_quality_stop = 0.8;
  } else {
    o.min_angle_deg = 30;
  }
  if (stop == PaperStop::kQ30Million) o.max_area = max_area;
  return o;
}

}  // namespace gdmr::bench
