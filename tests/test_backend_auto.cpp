// `--backend auto`'s size estimate (refine/size_estimate.h estimate_refined_size): from the initial mesh and
// the bounds, within a factor of the size refinement really reaches, so that auto takes the cpu backend for the
// small meshes a GPU would only slow down and a GPU for the large ones.
#include <gtest/gtest.h>

#include <string>

#include "api/backend_select.h"
#include "api/pipeline.h"
#include "refine/size_estimate.h"

namespace gdmr {
namespace {

const std::string kAssets = GDMR_ASSETS_DIR;

struct Sizes {
  uint64_t expected = 0, refined = 0;
};
Sizes expected_and_refined(const std::string& asset, double angle, double area, bool regional = false) {
  MeshOptions opt;
  opt.backend = "cpu";
  opt.min_angle_deg = angle;
  opt.max_area = area;
  opt.regional_areas = regional;
  Pipeline p(opt);
  p.read(MeshSource::from_file(kAssets + "/" + asset, false));
  p.triangulate();
  p.build_sizing();
  Sizes s;
  s.expected = estimate_refined_size(p.mesh(), p.refine_options()).triangles;
  p.start_refinement();
  p.run();
  s.refined = p.mesh().num_triangles();
  return s;
}

TEST(BackendAuto, AreaBoundedEstimateIsWithinAFactorOfTheRefinedSize) {
  for (double area : {4.0, 1.0}) {
    const Sizes s = expected_and_refined("lake_superior.poly", 30, area);
    SCOPED_TRACE("lake_superior -q30 -a" + std::to_string(area) + ": expected " + std::to_string(s.expected) +
                 ", refined " + std::to_string(s.refined));
    EXPECT_GT(double(s.expected), 0.8 * double(s.refined));
    EXPECT_LT(double(s.expected), 1.25 * double(s.refined));
  }
  // -a1 on Lake Superior is 126k triangles: below the GPU threshold, as the serial run is faster there.
  EXPECT_LT(expected_and_refined("lake_superior.poly", 30, 1.0).expected, kAutoGpuMinTriangles);
}

TEST(BackendAuto, QualityOnlyMeshesAreExpectedSmallButNotBelowTheirSize) {
  for (const char* asset : {"key.poly", "lake_superior.poly"}) {
    const Sizes s = expected_and_refined(asset, 30, -1);
    SCOPED_TRACE(std::string(asset) + " -q30: expected " + std::to_string(s.expected) + ", refined " +
                 std::to_string(s.refined));
    EXPECT_LT(s.expected, kAutoGpuMinTriangles);
    EXPECT_GE(double(s.expected), 0.5 * double(s.refined));
  }
}

TEST(BackendAuto, WithoutRefinementNothingIsExpectedBeyondTheInitialMesh) {
  MeshOptions opt;
  opt.backend = "cpu";
  Pipeline p(opt);
  p.read(MeshSource::from_file(kAssets + "/key.poly", false));
  p.triangulate();
  // No bound at all: every triangle counts as a quality-only one would (the estimate never asks for a GPU here).
  EXPECT_LT(estimate_refined_size(p.mesh(), p.refine_options()).triangles, kAutoGpuMinTriangles);
}

}  // namespace
}  // namespace gdmr
