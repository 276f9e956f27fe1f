// A Triangle switch string through the API (api/mesh_options.h apply_switches, read by api/cli_options.h as the
// CLI reads its switches): the fields it names, the ones it leaves alone, and the CLI's messages for mistakes.
#include <gtest/gtest.h>

#include <string>

#include "api/gdmr.h"

namespace gdmr {
namespace {

std::string option_error(const std::string& switches) {
  MeshOptions o;
  try {
    apply_switches(switches, o);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "(no OptionError)";
}

TEST(ApiSwitches, SwitchesSetTheirFieldsAndLeaveTheOthers) {
  MeshOptions o;
  o.backend = "cpu";
  o.max_iterations = 7;
  apply_switches("pq30a0.1", o);
  EXPECT_EQ(o.min_angle_deg, 30);
  EXPECT_EQ(o.max_area, 0.1);
  EXPECT_FALSE(o.regional_areas);
  EXPECT_EQ(o.backend, "cpu");
  EXPECT_EQ(o.max_iterations, 7);

  MeshOptions d;
  apply_switches("-DYYcaS100zQ", d);
  EXPECT_TRUE(d.conforming);
  EXPECT_TRUE(d.convex_hull);
  EXPECT_TRUE(d.regional_areas);
  EXPECT_EQ(d.no_steiner_on_segments, 2);
  EXPECT_EQ(d.max_steiner, 100);
  EXPECT_LT(d.min_angle_deg, 0);  // no -q: no angle bound

  MeshOptions q;
  apply_switches("q", q);
  EXPECT_EQ(q.min_angle_deg, 20.7);  // Triangle's default angle
  MeshOptions none;
  apply_switches("", none);
  EXPECT_FALSE(none.refines());
}

TEST(ApiSwitches, MistakesAreOptionErrorsInTheCliWords) {
  EXPECT_EQ(option_error("q60"), "-q60: the minimum angle must be at least 0 and below 60 degrees");
  EXPECT_EQ(option_error("pa0"), "-a0: the maximum area must be greater than zero");
  EXPECT_EQ(option_error("pk"), "unknown switch -k in '-pk' (gdmr -h lists the switches)");
  EXPECT_EQ(option_error("rq"), "-r (refine an existing mesh) is the CLI's: give the mesh as the input instead");
}

}  // namespace
}  // namespace gdmr
