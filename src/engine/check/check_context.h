// What the checker's passes share (check/checker.cpp runs them): the mesh and options, the report the passes
// write into, the error cap, the chunked loops that keep the report independent of the thread count, and the
// names and tests that more than one pass uses. Internal to check/: the public interface is check/checker.h.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "checker.h"
#include "parallel_chunks.h"
#include "../core/geometry.h"
#include "../core/predicates.h"  // kEps

namespace gdmr::checks {

inline std::string fmt_point(Vec2 p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g)", p.x, p.y);
  return buf;
}

inline std::string fmt_num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// One chunk's (or one serial pass's) errors: the first max_messages described, all counted.
struct Errors {
  size_t cap = 0;
  std::vector<std::string> messages;
  uint64_t count = 0;
  void add(const std::string& msg) {
    ++count;
    if (messages.size() < cap) messages.push_back(msg);
  }
};

class CheckContext {
 public:
  CheckContext(const Mesh& m, const CheckOptions& opt, CheckReport& r)
      : m(m), opt(opt), r(r), threads(check_threads(opt.threads, m.tri_v.size() / 3, opt.parallel_min_triangles)) {}

  const Mesh& m;
  const CheckOptions& opt;
  CheckReport& r;
  const unsigned threads;         // for the chunked passes (1: all on the calling thread)
  std::vector<uint8_t> tri_ok;    // ids valid and strictly counter-clockwise (the triangle pass fills it)

  // An error found on the calling thread, in the order of the passes.
  void error(const std::string& msg) {
    ++r.num_errors;
    if (r.errors.size() < opt.max_messages) r.errors.push_back(msg);
  }
  // A chunk's errors into the report, after those of the chunks before it: the same as reporting them serially.
  void merge(Errors& e) {
    r.num_errors += e.count;
    for (std::string& msg : e.messages) {
      if (r.errors.size() >= opt.max_messages) break;
      r.errors.push_back(std::move(msg));
    }
  }
  Errors chunk_errors() const { return Errors{opt.max_messages, {}, 0}; }

  // Runs body(begin, end, state) over the chunks of [0, n) on `threads` threads, one State per chunk (made by
  // init() on the worker, filled on its stack so that neighbouring chunks share no cache line, then stored in the
  // chunk's own slot), then hands the states to merge_one in chunk order.
  template <class State, class Init, class Body, class Merge>
  void chunked(size_t n, Init init, Body body, Merge merge_one) const {
    std::vector<State> states(num_chunks(n));
    for_each_chunk(n, threads, [&](size_t k, size_t begin, size_t end) {
      State st = init();
      body(static_cast<uint32_t>(begin), static_cast<uint32_t>(end), st);
      states[k] = std::move(st);
    });
    for (State& st : states) merge_one(st);
  }
  // The common case: a pass whose chunks only report errors.
  template <class Body>
  void chunked_errors(size_t n, Body body) {
    chunked<Errors>(n, [&] { return chunk_errors(); }, body, [&](Errors& e) { merge(e); });
  }

  std::string tri_name(uint32_t t) const {
    return "triangle " + std::to_string(t) + " (" + std::to_string(m.tri_v[3 * t]) + ", " +
           std::to_string(m.tri_v[3 * t + 1]) + ", " + std::to_string(m.tri_v[3 * t + 2]) + ")";
  }
  std::string edge_name(uint32_t ref) const {
    return "edge " + std::to_string(GDMR_EDGE_IDX(ref)) + " of triangle " + std::to_string(GDMR_EDGE_TRI(ref)) +
           " (" + std::to_string(m.org(ref)) + " -> " + std::to_string(m.dst(ref)) + ")";
  }
  std::string seg_name(uint32_t s) const {
    const Segment& g = m.segments[s];
    return "segment " + std::to_string(s) + " (" + std::to_string(g.a) + " -> " + std::to_string(g.b) + ")";
  }

  bool ids_ok(uint32_t t) const {
    const uint32_t nv = m.num_vertices();
    return m.tri_v[3 * t] < nv && m.tri_v[3 * t + 1] < nv && m.tri_v[3 * t + 2] < nv;
  }

  // Whether p lies on segment s: within 1e-9 of its length of the line through it, and between its endpoints.
  // The floor of a few ulps of the coordinates is there because a Steiner point computed in doubles cannot be
  // closer to the exact line than its own rounding, which for a short segment far from the origin exceeds 1e-9
  // of the length.
  bool on_segment(Vec2 p, uint32_t s) const {
    const Vec2 a = m.points[m.segments[s].a], b = m.points[m.segments[s].b];
    const Vec2 d = b - a;
    const double len2 = dot(d, d);
    if (len2 == 0) return p == a;
    const double len = std::sqrt(len2);
    const double mag = std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(b.x), std::fabs(b.y)});
    const double tol = 1e-9 * len + 8 * kEps * mag;
    const Vec2 ap = p - a;
    if (std::fabs(cross(d, ap)) / len > tol) return false;
    const double along = dot(d, ap) / len;
    return along >= -tol && along <= len + tol;
  }
};

}  // namespace gdmr::checks
