// Each Vulkan pass against its serial reference on the same mesh: candidates (points, kinds, locations,
// priorities, footprints), the census, insertion (bit-identical arrays: both backends allocate slots in the same
// order) and flipping (the same Delaunay triangulation). The comparisons are shared with the CUDA backend
// (tests/pass_compare.h).
#include <gtest/gtest.h>

#include "pass_compare.h"
#include "vk_test_support.h"

namespace gdmr {
namespace {

class VkPasses : public ::testing::TestWithParam<PassCase> {};

TEST_P(VkPasses, MatchSerialReference) {
  GDMR_REQUIRE_VULKAN(gpu);
  expect_passes_match_reference(*gpu, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Assets, VkPasses, ::testing::ValuesIn(pass_cases()), pass_case_name);

}  // namespace
}  // namespace gdmr
