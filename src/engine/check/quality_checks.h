// The checker's quality and bounds checks: the measures of every valid triangle (angles, radius-edge ratio,
// quality, area), the requested angle and area bounds with the small-input-angle exemption, and the expected total
// area. The triangle pass (check/topology_checks.cpp) calls measure() for each triangle it found valid, so a
// triangle's messages stay in the order a single loop gives them.
#pragma once
#include <cstdint>
#include <limits>
#include <vector>

#include "check_context.h"

namespace gdmr::checks {

// What one chunk of triangles measures. The total area of a million triangles is compared at a relative 1e-9,
// hence the compensated sum (chunk sums are combined compensated too).
struct TriangleMeasures {
  uint64_t exempt = 0, counted = 0;
  double min_ang = std::numeric_limits<double>::infinity(), max_ang = 0, max_re2 = 0;
  double min_area = std::numeric_limits<double>::infinity(), max_area = 0, quality_sum = 0;
  CompensatedSum area;
};

class QualityChecks {
 public:
  // Builds the segment incidence the exemption needs; the sizes must have been checked (endpoint ids in range).
  explicit QualityChecks(CheckContext& cx);

  // Triangle t, valid and counter-clockwise with corners a, b, c: its measures into `c`, bound violations into
  // `err`. su, sv: the caller's scratch (one pair per chunk).
  void measure(uint32_t t, Vec2 a, Vec2 b, Vec2 c, TriangleMeasures& out, Errors& err, std::vector<uint32_t>& su,
               std::vector<uint32_t>& sv) const;
  // Chunk measures merged in chunk order (as a serial loop would have found them: ties keep the first value).
  void merge(const TriangleMeasures& c);
  // The merged measures into the report, then the expected total area.
  void finish();

 private:
  void segments_of(uint32_t v, std::vector<uint32_t>& out) const;
  double angle_between(uint32_t s, uint32_t r, uint32_t p) const;
  bool exempt(uint32_t t, const TriangleShape& sh, std::vector<uint32_t>& su, std::vector<uint32_t>& sv) const;
  double rounding_area_slack() const;

  CheckContext& cx_;
  std::vector<uint32_t> inc_start_, inc_;  // segments incident to each vertex as an endpoint (CSR)
  TriangleMeasures total_;                 // merged, except the sums:
  CompensatedSum quality_sum_;
};

}  // namespace gdmr::checks
