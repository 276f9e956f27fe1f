// Every benchmark PSLG in assets/ through the whole pipeline (read, validate, triangulate, refine, check) at the
// classic angle bounds -q20.7 / -q30 / -q33, with an area bound, and as a conforming Delaunay triangulation (-D).
// The checker re-derives everything from the coordinates, so a pass here means the refined mesh really is a
// Delaunay triangulation of the domain, respecting every segment and hole, with the bounds met.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "random_pslg.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

struct Asset {
  const char* name;
  double min_input_angle_deg;  // as assets/PROVENANCE.md lists it
  // Divides the bounding-box area into the global area bound of the area-bounded run, chosen so that each asset
  // gives a few thousand triangles there (its domain fills a different part of its box).
  double bbox_divisor;
};

const Asset kAssets[] = {
    {"plate_with_hole", 90.00, 4000},    {"plate_with_hole_fine", 90.00, 4000},
    {"airfoil", 90.00, 4000},            {"africa", 21.51, 6000},
    {"africa_coarse", 54.63, 6000},      {"guitar", 103.70, 12000},
    {"key", 85.03, 8000},                {"lake_superior", 57.73, 12000},
    {"lake_superior_coarse", 37.12, 12000}, {"small_angles", 5.00, 4000},
    {"square_holes", 90.00, 4000},
};

const Asset& asset(const std::string& name) {
  for (const Asset& a : kAssets)
    if (name == a.name) return a;
  throw std::invalid_argument("no asset " + name);
}

std::string asset_path(const std::string& name) { return std::string(GDMR_ASSETS_DIR) + "/" + name + ".poly"; }

// A read and validated asset; validation must not need to repair anything in these curated files.
Pslg load(const std::string& name) {
  Pslg p = read_pslg(asset_path(name));
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  EXPECT_TRUE(warnings.empty()) << name << ": " << warnings.front();
  return p;
}

using Param = std::tuple<std::string, std::string>;  // backend, asset

class RefineAssets : public ::testing::TestWithParam<Param> {
 protected:
  void SetUp() override { GDMR_SKIP_IF_UNAVAILABLE(backend()); }
  const std::string& backend() const { return std::get<0>(GetParam()); }
  const std::string& name() const { return std::get<1>(GetParam()); }
};

// Refines a fresh initial triangulation of `pslg` and checks it as a converged run; returns the checker's report.
CheckReport refine_checked(const std::string& backend, const Pslg& pslg, const TriangulateOptions& topt,
                           const RefineOptions& opt, RefineReport* report_out,
                           uint32_t* triangles_out) {
  InitialTriangulation init = triangulate(pslg, topt);
  EXPECT_TRUE(init.warnings.empty()) << init.warnings.front();
  RefineOptions o = opt;
  o.max_steiner = 5'000'000;  // a runaway must fail, not hang
  o.max_iterations = 20'000;
  const RefineReport rep = refine_on(backend, init.mesh, o);
  EXPECT_EQ(rep.stop, StopReason::kConverged) << rep.stop_message;
  EXPECT_EQ(rep.final.poor, 0u) << "stopped as converged with poor triangles left";
  const CheckReport chk = check_mesh(init.mesh, converged_checks(pslg, init, opt));
  EXPECT_TRUE(chk.ok) << chk.num_errors << " errors:\n" << chk.summary();
  // Input vertices stay first and unmoved.
  EXPECT_EQ(init.mesh.num_input_vertices, pslg.points.size());
  for (uint32_t v = 0; v < pslg.points.size() && v < init.mesh.num_vertices(); ++v)
    if (!(init.mesh.points[v] == pslg.points[v])) {
      ADD_FAILURE() << "input vertex " << v << " moved";
      break;
    }
  if (report_out) *report_out = rep;
  if (triangles_out) *triangles_out = init.mesh.num_triangles();
  return chk;
}

TEST_P(RefineAssets, InputMatchesProvenance) {
  const Pslg p = load(name());
  EXPECT_NEAR(rpslg::min_input_angle(p), asset(name()).min_input_angle_deg, 0.006);
}

// -q20.7 (Ruppert's guarantee), -q30 and -q33 (what Triangle reaches in practice).
TEST_P(RefineAssets, QualityBounds) {
  const Pslg p = load(name());
  const Asset& a = asset(name());
  for (double q : {20.7, 30.0, 33.0}) {
    SCOPED_TRACE(name() + " -q" + std::to_string(q));
    RefineOptions opt;
    opt.quality = true;
    opt.min_angle_deg = q;
    RefineReport rep;
    uint32_t tris = 0;
    const CheckReport chk = refine_checked(backend(), p, {}, opt, &rep, &tris);
    EXPECT_EQ(chk.exempt_triangles, rep.exempt_triangles);  // the refiner's rule and the checker's agree
    if (a.min_input_angle_deg >= 60) {
      EXPECT_EQ(chk.exempt_triangles, 0u);
      EXPECT_EQ(rep.exempt_triangles, 0u);
    }
    std::printf("[ asset    ] %-22s -q%-4g %7u triangles, min angle %6.3f, exempt %llu (refiner %llu), %4u iterations, %.3f s\n",
                name().c_str(), q, tris, chk.min_angle_deg, static_cast<unsigned long long>(chk.exempt_triangles),
                static_cast<unsigned long long>(rep.exempt_triangles), rep.iterations, rep.seconds_total);
    if (HasFailure()) break;
  }
}

// -a from the bounding box, no angle bound: every triangle within the area, and the run still a conforming CDT.
TEST_P(RefineAssets, AreaBound) {
  const Pslg p = load(name());
  Vec2 lo = p.points[0], hi = p.points[0];
  for (Vec2 v : p.points) {
    lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
    hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
  }
  RefineOptions opt;
  opt.max_area = (hi.x - lo.x) * (hi.y - lo.y) / asset(name()).bbox_divisor;
  RefineReport rep;
  uint32_t tris = 0;
  const CheckReport chk = refine_checked(backend(), p, {}, opt, &rep, &tris);
  EXPECT_LE(chk.max_area_found, opt.max_area * (1 + 1e-12));
  // The bound was chosen for this size; a count far off means the area bound is not what drove refinement.
  EXPECT_GE(tris, 2000u);
  EXPECT_LE(tris, 20000u);
  std::printf("[ asset    ] %-22s -a%-10.4g %7u triangles, max area %.4g, min angle %6.3f, %.3f s\n", name().c_str(),
              opt.max_area, tris, chk.max_area_found, chk.min_angle_deg, rep.seconds_total);
}

// -D: start from the Delaunay triangulation of the vertices with segments recovered by splitting, then split every
// encroached subsegment. No quality bound; the result must be truly Delaunay, segment edges included.
TEST_P(RefineAssets, ConformingDelaunay) {
  const Pslg p = load(name());
  TriangulateOptions topt;
  topt.conforming = true;
  RefineOptions opt;  // quality off, no area bound: only encroached subsegments are split
  RefineReport rep;
  uint32_t tris = 0;
  // converged_checks asks for conforming (segment edges locally Delaunay too) in every converged run.
  refine_checked(backend(), p, topt, opt, &rep, &tris);
  std::printf("[ asset    ] %-22s -D %7u triangles, %llu Steiner points in refinement\n", name().c_str(), tris,
              static_cast<unsigned long long>(rep.steiner_points));
}

// -D with a quality bound: conforming and quality at once.
TEST_P(RefineAssets, ConformingWithQuality) {
  const Pslg p = load(name());
  TriangulateOptions topt;
  topt.conforming = true;
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = 25;
  opt.diametral_lenses = false;  // as -D sets it: every diametral circle empty, so converged_checks asks conforming
  refine_checked(backend(), p, topt, opt, nullptr, nullptr);
}

std::vector<Param> params() {
  std::vector<Param> out;
  for (const std::string& b : test_backends())
    for (const Asset& a : kAssets) out.emplace_back(b, a.name);
  return out;
}

INSTANTIATE_TEST_SUITE_P(Assets, RefineAssets, ::testing::ValuesIn(params()),
                         [](const ::testing::TestParamInfo<Param>& i) {
                           return std::get<0>(i.param) + "_" + std::get<1>(i.param);
                         });

}  // namespace
}  // namespace gdmr
