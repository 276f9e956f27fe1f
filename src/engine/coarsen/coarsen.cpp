#include "coarsen/coarsen.h"

#include <algorithm>
#include <chrono>

#include "coarsen/star_editor.h"
#include "core/geometry.h"
#include "core/predicates.h"
#include "refine/backend.h"
#include "refine/rule_params.h"
#include "refine/scaled_frame.h"
#include "refine/triangle_bounds.h"

namespace gdmr {
namespace {

// Where on the edge (u, v) a collapse tries its point, as a fraction of the way from u: the midpoint first.
constexpr double kCollapseAt[] = {0.5, 0.35, 0.65, 0.2, 0.8};

class Coarsener {
 public:
  Coarsener(Mesh& m, const RefineOptions& opt)
      : m_(m), opt_(opt), rules_(rule_params(opt)), ed_(m), changed_(m.num_vertices(), 0),
        removal_failed_(m.num_vertices(), 0), collapse_failed_(m.num_vertices(), 0) {}

  CoarsenReport run() {
    CoarsenReport r;
    r.ran = true;
    r.triangles_before = m_.num_triangles();
    for (uint32_t sweep = 0; sweep < kMaxCoarsenSweeps; ++sweep) {
      ++r.sweeps;
      uint64_t changed = 0;
      for (uint32_t v : candidates()) {
        if (!ed_.alive_vertex(v) || !ed_.star(v, ring_) || unchanged_since(v, ring_, removal_failed_[v])) continue;
        const StarEditor::Mark mk = ed_.mark();
        if (ed_.remove_vertex(v) && worst_new(mk) >= 0) {
          commit(mk);
          ++r.removed, ++changed;
        } else {
          ed_.rollback(mk);
          removal_failed_[v] = clock_;
        }
      }
      for (uint32_t u : candidates()) {
        if (!ed_.alive_vertex(u) || !ed_.star(u, ring_) || unchanged_since(u, ring_, collapse_failed_[u])) continue;
        neighbours(u);
        if (collapse(u)) {
          ++r.collapsed, ++changed;
        } else {
          collapse_failed_[u] = clock_;
        }
      }
      if (!changed) break;
    }
    ed_.compact();
    r.triangles_after = m_.num_triangles();
    return r;
  }

 private:
  // An edit is kept: the vertices of its triangles are marked changed, so that points that failed before near
  // them are tried again in the next sweep (and points whose surroundings did not change are not).
  void commit(const StarEditor::Mark& mk) {
    ++clock_;
    for (uint32_t t = static_cast<uint32_t>(mk.triangles); t < m_.num_triangles(); ++t)
      if (ed_.alive_triangle(t))
        for (int i = 0; i < 3; ++i) changed_[m_.v(t, i)] = clock_;
    ed_.commit();
  }

  // Whether nothing around v (whose star is `ring`) changed since `failed` (0: never tried).
  bool unchanged_since(uint32_t v, const std::vector<uint32_t>& ring, uint64_t failed) const {
    if (failed == 0 || changed_[v] > failed) return false;
    for (uint32_t t : ring)
      for (int i = 0; i < 3; ++i)
        if (changed_[m_.v(t, i)] > failed) return false;
    return true;
  }

  bool free_steiner(uint32_t v) const {
    return v >= m_.num_input_vertices && m_.vert_kind[v] == GDMR_VERT_FREE && ed_.alive_vertex(v);
  }

  // The free Steiner points with a closed star, fewest triangles around first (ties by index).
  std::vector<uint32_t> candidates() {
    std::vector<std::pair<uint32_t, uint32_t>> order;
    for (uint32_t v = m_.num_input_vertices; v < m_.num_vertices(); ++v)
      if (free_steiner(v) && ed_.star(v, ring_)) order.emplace_back(static_cast<uint32_t>(ring_.size()), v);
    std::sort(order.begin(), order.end());
    std::vector<uint32_t> out(order.size());
    for (size_t k = 0; k < order.size(); ++k) out[k] = order[k].second;
    return out;
  }

  // The free Steiner neighbours of u (whose star is in ring_) to collapse it with, by index. A neighbour v whose own
  // collapses all failed with nothing around it changed since is left out: (v, u) tried the same points as (u, v)
  // would (kCollapseAt is symmetric, and the two removals leave the same Delaunay triangulation in either order).
  void neighbours(uint32_t u) {
    nbrs_.clear();
    for (uint32_t t : ring_)
      for (int i = 0; i < 3; ++i) {
        const uint32_t x = m_.v(t, i);
        if (x != u && free_steiner(x)) nbrs_.push_back(x);
      }
    std::sort(nbrs_.begin(), nbrs_.end());
    nbrs_.erase(std::unique(nbrs_.begin(), nbrs_.end()), nbrs_.end());
    nbrs_.erase(std::remove_if(nbrs_.begin(), nbrs_.end(),
                               [&](uint32_t v) {
                                 return collapse_failed_[v] && ed_.star(v, other_) &&
                                        unchanged_since(v, other_, collapse_failed_[v]);
                               }),
                nbrs_.end());
  }

  // The largest radius-edge ratio (squared) among the live triangles made since `mk`; -1 when one of them breaks
  // a bound (a bad angle or too large an area).
  double worst_new(const StarEditor::Mark& mk) const {
    double worst = 0;
    for (uint32_t t = static_cast<uint32_t>(mk.triangles); t < m_.num_triangles(); ++t) {
      if (!ed_.alive_triangle(t)) continue;
      const Vec2 a = m_.points[m_.v(t, 0)], b = m_.points[m_.v(t, 1)], c = m_.points[m_.v(t, 2)];
      const TriangleShape sh = shape(a, b, c);
      const double re2 = sh.radius_edge2();
      if (re2 > rules_.ratio_bound2) return -1;
      const double amax = triangle_area_bound(opt_, m_, m_.tri_region[t], a, b, c);
      if (amax > 0 && sh.area > amax) return -1;
      worst = std::max(worst, re2);
    }
    return worst;
  }

  // The live triangle made since `mk` that holds p strictly inside; GDMR_NONE if none does.
  uint32_t holder(const StarEditor::Mark& mk, Vec2 p) const {
    for (uint32_t t = static_cast<uint32_t>(mk.triangles); t < m_.num_triangles(); ++t) {
      if (!ed_.alive_triangle(t)) continue;
      const Vec2 a = m_.points[m_.v(t, 0)], b = m_.points[m_.v(t, 1)], c = m_.points[m_.v(t, 2)];
      if (orient2d(a, b, p) > 0 && orient2d(b, c, p) > 0 && orient2d(c, a, p) > 0) return t;
    }
    return GDMR_NONE;
  }

  // Puts u (removed) back at `at` of the way to v's old point; the new triangles' worst ratio, -1 if none.
  double try_point(const StarEditor::Mark& mk, uint32_t u, Vec2 pu, Vec2 pv, double at) {
    const Vec2 p = pu + (pv - pu) * at;
    ed_.place_vertex(u, p);
    const uint32_t t = holder(mk, p);
    if (t == GDMR_NONE || !ed_.insert_vertex(u, t, opt_.conforming)) return -1;
    return worst_new(mk);
  }

  // Collapses u with the first neighbour in nbrs_ for which one of kCollapseAt's points works (u's removal is
  // done once for all of them).
  bool collapse(uint32_t u) {
    if (nbrs_.empty()) return false;
    const Vec2 pu = m_.points[u];
    const StarEditor::Mark mk = ed_.mark();
    if (!ed_.remove_vertex(u)) {
      ed_.rollback(mk);
      return false;
    }
    for (uint32_t v : nbrs_) {
      const Vec2 pv = m_.points[v];
      const StarEditor::Mark without_u = ed_.mark();
      if (!ed_.remove_vertex(v)) {
        ed_.rollback(without_u);
        continue;
      }
      double best = -1, best_at = 0;
      for (double at : kCollapseAt) {
        const StarEditor::Mark trial = ed_.mark();
        const double w = try_point(mk, u, pu, pv, at);
        if (w >= 0 && (best < 0 || w < best)) best = w, best_at = at;
        ed_.rollback(trial);
      }
      if (best >= 0 && try_point(mk, u, pu, pv, best_at) >= 0) {
        commit(mk);
        return true;
      }
      ed_.rollback(without_u);
    }
    ed_.rollback(mk);
    return false;
  }

  Mesh& m_;
  const RefineOptions& opt_;
  RuleParams rules_;
  StarEditor ed_;
  std::vector<uint32_t> ring_, other_, nbrs_;
  uint64_t clock_ = 1;  // counts kept edits
  std::vector<uint64_t> changed_;  // per vertex: the clock of the last kept edit that touched it
  std::vector<uint64_t> removal_failed_, collapse_failed_;  // per vertex: the clock when that edit last failed
};

}  // namespace

CoarsenReport coarsen(Mesh& m, const RefineOptions& opt, TriangleCensus* census) {
  const auto t0 = std::chrono::steady_clock::now();
  const ScaledFrame frame = ScaledFrame::for_points(m.points);
  RefineOptions o = opt;
  std::vector<Vec2> input_points;
  if (!frame.identity()) {
    input_points.assign(m.points.begin(), m.points.begin() + m.num_input_vertices);
    frame.to_frame(m);
    frame.to_frame(o);
  }
  CoarsenReport r = Coarsener(m, o).run();
  if (census) *census = host_census(m, o);
  if (!frame.identity()) {
    frame.to_input(m);
    std::copy(input_points.begin(), input_points.end(), m.points.begin());  // as the Refiner gives them back
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace gdmr
