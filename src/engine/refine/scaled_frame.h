// Meshing far from 1 in magnitude. Squared lengths of coordinates near 1e-300 underflow to 0 and those of 1e300
// overflow to infinity, so angles, areas and circumcentres come out as 0, NaN or inf there, and the GPU's exact
// predicates hold only for coordinates between about 2^-200 and 2^200 (shaders/predicates.glsl). When the largest
// coordinate magnitude of a mesh lies outside [2^-64, 2^64), the work is done in a frame scaled by a power of two
// 2^e that brings it into [1, 2): such a scale changes only exponents, so it is exact both ways (no coordinate is
// rounded, none of the input vertices moves), and every floating-point operation in the frame gives exactly the
// frame image of what it would give without over- or underflow. Results are handed back scaled by 2^-e.
//
// There is deliberately no translation: shifting 1e9 + 1e-3 to the origin would round it. Inputs far from the
// origin with small features need none: their coordinates are well inside the window, and every measure the
// refiner takes is formed from differences of nearby points.
//
// This file knows which quantities carry a unit and so must follow the points into the frame: lengths (vertices,
// hole and region seeds, the sizing field's grid and sizes) scale by 2^e, areas (-a, regional bounds) by 4^e.
// Anything new with a length or area in RefineOptions must be scaled in to_frame() below, or it is silently wrong
// for inputs outside the window (and only for them). The checker's options (its expected area too) are scaled the
// same way in check/scaled_check.cpp, which refine/ does not see.
#pragma once
#include <span>
#include <vector>

#include "../core/mesh.h"
#include "../core/pslg.h"
#include "../core/refine_options.h"

namespace gdmr {

class ScaledFrame {
 public:
  // The largest coordinate magnitude may lie in [2^-kWindowExponent, 2^kWindowExponent) without a frame.
  static constexpr int kWindowExponent = 64;

  ScaledFrame() = default;  // the identity
  // The frame for these points: the identity unless their largest |coordinate| is outside the window (or all 0).
  static ScaledFrame for_points(std::span<const Vec2> points);
  static ScaledFrame with_exponent(int e) { return ScaledFrame(e); }

  int exponent() const { return e_; }
  bool identity() const { return e_ == 0; }

  Vec2 to_frame(Vec2 p) const;
  Vec2 to_input(Vec2 p) const;
  double length_to_input(double l) const;
  // Areas scale by 4^e. A bound <= 0 means "none" and stays as it is.
  double area_to_input(double a) const;
  double bound_to_frame(double area_bound) const;
  double bound_to_input(double area_bound) const;

  // Vertices and the regional area bounds.
  void to_frame(Mesh& m) const;
  void to_input(Mesh& m) const;
  // Vertices, hole and region seeds, regional area bounds.
  void to_frame(Pslg& p) const;
  // The global area bound (-a) and the sizing field (replaced by a scaled copy). Regional bounds live in the mesh
  // and move with it.
  void to_frame(RefineOptions& o) const;

 private:
  explicit ScaledFrame(int e) : e_(e) {}
  int e_ = 0;  // frame coordinate = input coordinate * 2^e_
};

}  // namespace gdmr
