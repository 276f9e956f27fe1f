// Input the initial triangulation refuses: a hole outside the domain or on a segment, an empty domain, a segment
// with no domain on either side. Each is an InputError naming the file and line.
#include <gtest/gtest.h>

#include "core/error.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr {
namespace {

// A unit square (lines 3-6 of a pretend file "sq.poly") with optional extras.
Pslg square() {
  Pslg p;
  p.source = "sq.poly";
  p.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  p.point_markers.assign(4, 1);
  p.segments = {{0, 1, 1}, {1, 2, 1}, {2, 3, 1}, {3, 0, 1}};
  for (int i = 0; i < 4; ++i) p.segment_lines.push_back({"sq.poly", 8 + i});
  p.has_segments_section = true;
  return p;
}

// Strict (--strict-segments): segments outside the domain are refused, not dropped (test_messy_input.cpp).
std::string error_of(const Pslg& p) {
  try {
    TriangulateOptions strict;
    strict.drop_stray_segments = false;
    triangulate(p, strict);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TriangulateErrors, HoleOutsideTheDomain) {
  Pslg p = square();
  p.holes = {{{2, 2}}};
  p.hole_lines = {{"sq.poly", 14}};
  EXPECT_EQ(error_of(p), "sq.poly:14: hole 1 lies outside the domain");
}

TEST(TriangulateErrors, HoleOnASegment) {
  Pslg p = square();
  p.holes = {{{0.5, 0}}};
  p.hole_lines = {{"sq.poly", 14}};
  EXPECT_EQ(error_of(p), "sq.poly:14: hole 1 lies on a segment");
}

TEST(TriangulateErrors, HoleEatsEverything) {
  Pslg p = square();
  p.holes = {{{0.5, 0.5}}};
  p.hole_lines = {{"sq.poly", 14}};
  EXPECT_NE(error_of(p).find("sq.poly: the domain is empty"), std::string::npos) << error_of(p);
}

// Found by the fuzzer: a dangling segment sticking out of the domain used to vanish silently from the mesh.
TEST(TriangulateErrors, SegmentOutsideTheDomain) {
  Pslg p = square();
  p.points.push_back({2, 2});
  p.point_markers.push_back(1);
  p.segments.push_back({2, 4, 1});
  p.segment_lines.push_back({"sq.poly", 12});
  p.first_index = 1;
  EXPECT_EQ(error_of(p), "sq.poly:12: segment 5 lies outside the domain (in a hole or the exterior): it cannot be meshed");
  // Inside the domain the same kind of dangling segment is fine.
  Pslg q = square();
  q.points.push_back({0.5, 0.5});
  q.point_markers.push_back(0);
  q.segments.push_back({0, 4, 0});
  q.segment_lines.push_back({"sq.poly", 12});
  EXPECT_EQ(error_of(q), "");
}

}  // namespace
}  // namespace gdmr
