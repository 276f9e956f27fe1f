// The broad phase of PSLG validation (io/pslg_validate.cpp): which segments and vertices can meet, found with a
// uniform grid so that only pairs within one cell reach the exact tests.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "../core/predicates.h"
#include "../core/pslg.h"

namespace gdmr {

// ---- Broad phase -----------------------------------------------------------------------------------------------
// A uniform grid over the vertices' bounding box with about one cell per segment (or per few vertices). Each vertex lies in one cell;
// each segment is entered in every cell its points can fall in (walking the segment along its major axis, not its
// whole bounding box, so long diagonal segments cost O(length) cells). Two segments that meet, or a vertex on a
// segment, therefore share a cell, and only pairs within a cell reach the exact tests.
//
// Conservativeness: cell() is a monotone function of the coordinates, so bounding-box ranges are exact; inside
// one column (row) the segment's extent is interpolated in floating point and widened by a margin far above the
// rounding error of those few operations (a few ulps of the largest coordinate).
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<Vec2>& pts, const std::vector<Segment>& segs) {
    lo_ = hi_ = pts[0];
    for (const Vec2& q : pts) {
      lo_.x = std::min(lo_.x, q.x);
      lo_.y = std::min(lo_.y, q.y);
      hi_.x = std::max(hi_.x, q.x);
      hi_.y = std::max(hi_.y, q.y);
    }
    const double w = hi_.x - lo_.x, h = hi_.y - lo_.y;
    const double m = std::max({std::fabs(lo_.x), std::fabs(lo_.y), std::fabs(hi_.x), std::fabs(hi_.y), w, h});
    margin_ = 16 * kEps * m;
    // About one cell per segment, shaped like the box; more when vertices outnumber segments by far (a few
    // constraints among many free points), so that the vertex-on-segment tests stay local too.
    const double target = static_cast<double>(std::max<size_t>({segs.size(), pts.size() / 4, 1}));
    double nx = 1, ny = 1;
    if (w > 0 && h > 0) {
      nx = std::clamp(std::ceil(std::sqrt(target * w / h)), 1.0, target);
      ny = std::clamp(std::ceil(target / nx), 1.0, target);
    } else if (w > 0) {
      nx = target;
    } else if (h > 0) {
      ny = target;
    }
    nx_ = static_cast<uint32_t>(nx);
    ny_ = static_cast<uint32_t>(ny);
    inv_x_ = w > 0 ? nx_ / w : 0;
    inv_y_ = h > 0 ? ny_ / h : 0;
    if (!std::isfinite(inv_x_)) nx_ = 1, inv_x_ = 0;  // a box too thin to divide: one column
    if (!std::isfinite(inv_y_)) ny_ = 1, inv_y_ = 0;
    cw_ = w / nx_;
    ch_ = h / ny_;

    // Counting pass, then filling pass (compressed rows: no per-cell vectors).
    const size_t cells = num_cells();
    seg_start_.assign(cells + 1, 0);
    for (const Segment& s : segs) visit(pts[s.a], pts[s.b], [&](uint32_t c) { ++seg_start_[c + 1]; });
    for (size_t c = 0; c < cells; ++c) seg_start_[c + 1] += seg_start_[c];
    seg_ids_.resize(seg_start_[cells]);
    std::vector<uint32_t> fill(seg_start_.begin(), seg_start_.end() - 1);
    for (uint32_t i = 0; i < segs.size(); ++i)
      visit(pts[segs[i].a], pts[segs[i].b], [&](uint32_t c) { seg_ids_[fill[c]++] = i; });

    pt_start_.assign(cells + 1, 0);
    for (const Vec2& q : pts) ++pt_start_[cell(q) + 1];
    for (size_t c = 0; c < cells; ++c) pt_start_[c + 1] += pt_start_[c];
    pt_ids_.resize(pts.size());
    fill.assign(pt_start_.begin(), pt_start_.end() - 1);
    for (uint32_t i = 0; i < pts.size(); ++i) pt_ids_[fill[cell(pts[i])]++] = i;
  }

  uint32_t num_cells() const { return nx_ * ny_; }
  std::span<const uint32_t> segments_in(uint32_t c) const {
    return {seg_ids_.data() + seg_start_[c], seg_ids_.data() + seg_start_[c + 1]};
  }
  std::span<const uint32_t> points_in(uint32_t c) const {
    return {pt_ids_.data() + pt_start_[c], pt_ids_.data() + pt_start_[c + 1]};
  }

 private:
  static uint32_t index(double t, uint32_t n) {
    if (!(t > 0)) return 0;
    if (t >= n) return n - 1;
    return static_cast<uint32_t>(t);
  }
  uint32_t col(double x) const { return index((x - lo_.x) * inv_x_, nx_); }
  uint32_t row(double y) const { return index((y - lo_.y) * inv_y_, ny_); }
  uint32_t cell(Vec2 q) const { return row(q.y) * nx_ + col(q.x); }

  // Calls f once for every cell segment ab may touch.
  template <class F>
  void visit(Vec2 a, Vec2 b, F&& f) const {
    const double xlo = std::min(a.x, b.x), xhi = std::max(a.x, b.x);
    const double ylo = std::min(a.y, b.y), yhi = std::max(a.y, b.y);
    const uint32_t c0 = col(xlo), c1 = col(xhi), r0 = row(ylo), r1 = row(yhi);
    if (c0 == c1 || r0 == r1 || (c1 - c0 + 1) * uint64_t(r1 - r0 + 1) <= 4) {
      for (uint32_t r = r0; r <= r1; ++r)
        for (uint32_t c = c0; c <= c1; ++c) f(r * nx_ + c);
      return;
    }
    const double m = margin_;
    if (std::fabs(b.x - a.x) >= std::fabs(b.y - a.y)) {
      const double slope = (b.y - a.y) / (b.x - a.x);  // |slope| <= 1 keeps the interpolation error small
      for (uint32_t c = c0; c <= c1; ++c) {
        const double xl = std::max(xlo, lo_.x + c * cw_ - m), xr = std::min(xhi, lo_.x + (c + 1) * cw_ + m);
        const double y1 = a.y + (xl - a.x) * slope, y2 = a.y + (xr - a.x) * slope;
        const uint32_t rl = std::max(r0, row(std::min(y1, y2) - 2 * m));
        const uint32_t rr = std::min(r1, row(std::max(y1, y2) + 2 * m));
        for (uint32_t r = rl; r <= rr; ++r) f(r * nx_ + c);
      }
    } else {
      const double slope = (b.x - a.x) / (b.y - a.y);
      for (uint32_t r = r0; r <= r1; ++r) {
        const double yl = std::max(ylo, lo_.y + r * ch_ - m), yr = std::min(yhi, lo_.y + (r + 1) * ch_ + m);
        const double x1 = a.x + (yl - a.y) * slope, x2 = a.x + (yr - a.y) * slope;
        const uint32_t cl = std::max(c0, col(std::min(x1, x2) - 2 * m));
        const uint32_t cr = std::min(c1, col(std::max(x1, x2) + 2 * m));
        for (uint32_t c = cl; c <= cr; ++c) f(r * nx_ + c);
      }
    }
  }

  Vec2 lo_, hi_;
  double margin_ = 0, inv_x_ = 0, inv_y_ = 0, cw_ = 0, ch_ = 0;
  uint32_t nx_ = 1, ny_ = 1;
  std::vector<uint32_t> seg_start_, seg_ids_, pt_start_, pt_ids_;
};

// ---- Validation ------------------------------------------------------------------------------------------------
// Validation of one PSLG. Items are named in the user's numbering, which survives removals through *_orig_.

}  // namespace gdmr
