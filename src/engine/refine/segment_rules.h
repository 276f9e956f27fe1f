// Rules about input segments that every backend applies identically: where an encroached subsegment is split
// (midpoint, or a concentric shell around a small input angle) and which skinny triangles are left alone because a
// small input angle makes them unavoidable. The GLSL and CUDA passes implement the same formulas
// (shaders/segment_rules.glsl); the pass tests compare them against these.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../core/mesh.h"

namespace gdmr {

// Per input segment: GDMR_SEG_SMALL_A / _B (layout.h) when its endpoint a / b meets another segment at an angle
// below the threshold (those ends get the triangle exemption), GDMR_SEG_SHARED_A / _B when it meets another
// segment there at all (informational: shells follow acute_ends, from the mesh).
std::vector<uint32_t> small_angle_flags(const Mesh& m, double threshold_deg);

// Does subsegment edge e meet another subsegment at its org (at_a) / dst (at_b) inside one of its two triangles?
// That is Triangle 1.6's test for an "acute" end: the two segments span a single triangle's corner there.
void acute_ends(const Mesh& m, uint32_t e, bool& at_a, bool& at_b);

// Split point of subsegment edge e (an edge reference). With shells on, a subsegment with an acute end
// (acute_ends; the dst end when both are) is split at the power-of-two distance from that vertex nearest to half
// its length (Ruppert / Shewchuk's concentric shells, where Triangle applies them): subsegments around a small
// corner then end on common circles, so they stop encroaching each other. Every other subsegment is split at its
// midpoint: at the obtuse corners of a boundary a shell split only leaves an uneven subsegment, and meshes grade
// faster without it.
Vec2 split_point(const Mesh& m, bool shells, uint32_t e);

// Whether splitting edge e (an edge reference) at p leaves every new triangle strictly counter-clockwise (exact
// orient2d against the apex on each side). A split point is rounded to doubles, so it lies off a slanted edge by
// up to half an ulp of its coordinates; where an edge is only a few ulps long (features of 1e-7 at an offset of
// 1e9) that can put it beyond an apex's line, and the split would fold a triangle over. Such a split cannot be
// made at this precision: every backend then emits no candidate for it (cavity.glsl, cuda_locate.cuh mirror it).
bool split_keeps_orientation(const Mesh& m, uint32_t e, Vec2 p);

// True when the triangle's shortest edge joins two points lying on different segments that meet at a shared input
// vertex with a small angle, at the same distance from that vertex (on one concentric shell): such a triangle
// cannot be improved (splitting it only makes a smaller copy), so refinement leaves it, as Triangle does. The
// point math (shell_split_point, midpoint, on_one_shell) is core/rules_math.h's; this is the mesh lookup around it.
bool exempt_small_angle(const Mesh& m, const std::vector<uint32_t>& flags, uint32_t t);

}  // namespace gdmr
