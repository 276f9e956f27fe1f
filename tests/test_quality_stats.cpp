// Quality statistics on triangles whose angles and shape measures are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "check/quality_stats.h"

namespace gdmr {
namespace {

Mesh one_triangle(Vec2 a, Vec2 b, Vec2 c) {
  Mesh m;
  m.points = {a, b, c};
  m.vert_kind.assign(3, GDMR_VERT_INPUT);
  m.num_input_vertices = 3;
  m.add_triangle(0, 1, 2, GDMR_NONE);
  return m;
}

template <size_t N>
uint64_t total(const std::array<uint64_t, N>& h) {
  return std::accumulate(h.begin(), h.end(), uint64_t{0});
}

TEST(QualityStats, EquilateralTriangle) {
  const QualityStats s = quality_stats(one_triangle({0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}));
  EXPECT_EQ(s.triangles, 1u);
  EXPECT_NEAR(s.min_angle_deg, 60, 1e-9);
  EXPECT_NEAR(s.max_angle_deg, 60, 1e-9);
  EXPECT_NEAR(s.mean_quality, 1, 1e-12);
  EXPECT_NEAR(s.min_quality, 1, 1e-12);
  EXPECT_NEAR(s.max_radius_edge, 1 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.total_area, std::sqrt(3.0) / 4, 1e-15);
  EXPECT_NEAR(s.max_aspect_ratio, 2 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.shortest_altitude, std::sqrt(3.0) / 2, 1e-12);
  // All three angles are 60 degrees, even though acos gives 60 only to within rounding.
  EXPECT_EQ(s.angle_histogram[6], 3u);
  EXPECT_EQ(s.min_angle_histogram[6], 1u);
  EXPECT_EQ(s.aspect_histogram[0], 1u);
  EXPECT_EQ(total(s.angle_histogram), 3u);
  EXPECT_EQ(total(s.min_angle_histogram), 1u);
}

TEST(QualityStats, RightIsoscelesTriangle) {
  const QualityStats s = quality_stats(one_triangle({0, 0}, {1, 0}, {0, 1}));
  EXPECT_NEAR(s.min_angle_deg, 45, 1e-9);
  EXPECT_NEAR(s.max_angle_deg, 90, 1e-9);
  EXPECT_NEAR(s.mean_quality, std::sqrt(3.0) / 2, 1e-12);  // 4 sqrt(3) * 0.5 / (1 + 1 + 2)
  EXPECT_NEAR(s.max_radius_edge, std::sqrt(0.5), 1e-12);    // R = sqrt(2) / 2, shortest edge 1
  EXPECT_EQ(s.min_area, 0.5);
  EXPECT_EQ(s.max_area, 0.5);
  EXPECT_EQ(s.shortest_edge, 1);
  EXPECT_NEAR(s.longest_edge, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(s.max_aspect_ratio, 2, 1e-12);
  EXPECT_EQ(s.angle_histogram[4], 2u);  // 45, 45
  EXPECT_EQ(s.angle_histogram[9], 1u);  // 90 lands in 90-100
  EXPECT_EQ(s.min_angle_histogram[4], 1u);
  EXPECT_EQ(s.aspect_histogram[1], 1u);  // exactly 2: the "1.5 - 2" bin, as Triangle counts it
  EXPECT_EQ(total(s.angle_histogram), 3u);
}

TEST(QualityStats, SeveralTrianglesHistogramSums) {
  // A fan of triangles around the origin with different shapes.
  Mesh m;
  m.points = {{0, 0}, {1, 0}, {1, 1}, {-0.2, 3}, {-2, 0.1}, {-1, -1}, {0.5, -0.05}};
  m.vert_kind.assign(m.points.size(), GDMR_VERT_INPUT);
  m.num_input_vertices = m.num_vertices();
  for (uint32_t k = 1; k < 6; ++k) m.add_triangle(0, k, k + 1, GDMR_NONE);
  m.add_triangle(0, 6, 1, GDMR_NONE);
  const QualityStats s = quality_stats(m);
  EXPECT_EQ(s.triangles, 6u);
  EXPECT_EQ(total(s.angle_histogram), 18u);
  EXPECT_EQ(total(s.min_angle_histogram), 6u);
  EXPECT_EQ(total(s.aspect_histogram), 6u);
  EXPECT_LE(s.min_angle_deg, s.max_angle_deg);
  EXPECT_LT(s.min_quality, s.mean_quality);
  // The fan covers the polygon 1..6 exactly once: its shoelace area.
  double shoelace = 0;
  for (uint32_t k = 1; k <= 6; ++k) {
    const Vec2 a = m.points[k], b = m.points[k == 6 ? 1 : k + 1];
    shoelace += a.x * b.y - a.y * b.x;
  }
  EXPECT_NEAR(s.total_area, shoelace / 2, 1e-12);
  // The sliver 0-6-1 holds the smallest angle: atan2(0.05, 0.5) at the origin.
  EXPECT_NEAR(s.min_angle_deg, std::atan2(0.05, 0.5) * 180 / M_PI, 1e-9);
  EXPECT_EQ(s.min_angle_histogram[0], 1u);
}

TEST(QualityStats, AngleBinsEdges) {
  EXPECT_EQ(angle_bin(0), 0);
  EXPECT_EQ(angle_bin(9.99), 0);
  EXPECT_EQ(angle_bin(10), 1);
  EXPECT_EQ(angle_bin(59.999999999999), 6);  // rounding of an exact 60
  EXPECT_EQ(angle_bin(179.9), 17);
  EXPECT_EQ(angle_bin(180), 17);
}

TEST(QualityStats, DegenerateAndEmpty) {
  const QualityStats e = quality_stats(Mesh{});
  EXPECT_EQ(e.triangles, 0u);
  EXPECT_EQ(total(e.angle_histogram), 0u);
  // Collinear: angles 0, 0, 180, zero quality, infinite radius-edge ratio.
  const QualityStats d = quality_stats(one_triangle({0, 0}, {1, 0}, {2, 0}));
  EXPECT_EQ(d.triangles, 1u);
  EXPECT_EQ(d.min_quality, 0);
  EXPECT_TRUE(std::isinf(d.max_radius_edge));
  EXPECT_EQ(d.angle_histogram[0], 2u);
  EXPECT_EQ(d.angle_histogram[17], 1u);
  // Two coincident vertices: still three angles in the histogram.
  const QualityStats c = quality_stats(one_triangle({0, 0}, {0, 0}, {1, 1}));
  EXPECT_EQ(total(c.angle_histogram), 3u);
}

TEST(QualityStats, FormatHasTheTables) {
  const std::string s = format_quality_stats(quality_stats(one_triangle({0, 0}, {1, 0}, {0, 1})));
  EXPECT_NE(s.find("Mesh quality statistics (1 triangles)"), std::string::npos) << s;
  EXPECT_NE(s.find("Smallest angle:"), std::string::npos);
  EXPECT_NE(s.find("Angle histogram"), std::string::npos);
  EXPECT_NE(s.find(" 40 -  50 degrees:         2"), std::string::npos) << s;
  EXPECT_NE(s.find(" 90 - 100 degrees:         1"), std::string::npos) << s;
  EXPECT_NE(s.find("aspect ratio histogram"), std::string::npos);
}

}  // namespace
}  // namespace gdmr
