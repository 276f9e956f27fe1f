#include "io/stats_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/geometry.h"
#include "io/triangle_writer.h"

namespace gdmr {

namespace {

// A tiny JSON emitter: enough structure to get commas right, nothing more.
class Json {
 public:
  explicit Json(TextFile& f) : f_(f) {}
  Json& begin(const char* key = nullptr, char bracket = '{') {
    sep(key);
    f_.put(bracket);
    first_ = true;
    ++depth_;
    return *this;
  }
  Json& end(char bracket = '}') {
    --depth_;
    newline();
    f_.put(bracket);
    first_ = false;
    return *this;
  }
  Json& str(const char* key, const std::string& v) {
    sep(key);
    quote(v);
    return *this;
  }
  Json& boolean(const char* key, bool v) {
    sep(key);
    f_.put(v ? "true" : "false", v ? 4 : 5);
    return *this;
  }
  template <class Int>
  Json& integer(const char* key, Int v) {
    sep(key);
    f_.num(v);
    return *this;
  }
  Json& real(const char* key, double v) {
    sep(key);
    if (std::isfinite(v))
      f_.num(v);
    else
      f_.put("null", 4);
    return *this;
  }

 private:
  void newline() {
    f_.put('\n');
    for (int i = 0; i < depth_; ++i) f_.put("  ", 2);
  }
  void sep(const char* key) {
    if (depth_ > 0) {
      if (!first_) f_.put(',');
      newline();
    }
    first_ = false;
    if (key) {
      quote(key);
      f_.put(": ", 2);
    }
  }
  void quote(const std::string& s) {
    f_.put('"');
    for (unsigned char c : s) {
      switch (c) {
        case '"': f_.put("\\\"", 2); break;
        case '\\': f_.put("\\\\", 2); break;
        case '\n': f_.put("\\n", 2); break;
        case '\r': f_.put("\\r", 2); break;
        case '\t': f_.put("\\t", 2); break;
        default:
          if (c < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", c);
            f_.put(b, 6);
          } else {
            f_.put(static_cast<char>(c));  // UTF-8 passes through untouched
          }
      }
    }
    f_.put('"');
  }
  TextFile& f_;
  bool first_ = true;
  int depth_ = 0;
};

void census(Json& j, const char* key, const TriangleCensus& c) {
  j.begin(key);
  j.integer("triangles", c.triangles).integer("poor", c.poor).integer("exempt", c.exempt);
  j.integer("rejected", c.rejected).real("mean_quality", c.mean_quality).real("worst_ratio", c.worst_ratio);
  j.end();
}

}  // namespace

void write_stats_json(const std::string& path, const Mesh& m, const RefineReport& r, const RefineOptions& o,
                      const std::string& backend, const std::string& input_path, double seconds_read,
                      double seconds_triangulate, double seconds_write) {
  // Quality measured on the final mesh. A triangle with a zero-length edge gives NaN angles: fmin/fmax skip it
  // and no histogram bin counts it. An empty mesh leaves +-inf, which the writer turns into null.
  const double inf = std::numeric_limits<double>::infinity();
  double min_angle = inf, max_angle = -inf, min_q = inf, sum_q = 0;
  uint64_t hist[6] = {};
  uint64_t subsegments = 0;
  for (uint32_t t = 0; t < m.num_triangles(); ++t) {
    const TriangleShape s = shape(m.points[m.tri_v[3 * t]], m.points[m.tri_v[3 * t + 1]], m.points[m.tri_v[3 * t + 2]]);
    const double lo = s.min_angle_deg(), hi = s.max_angle_deg(), q = s.quality();
    min_angle = std::fmin(min_angle, lo);
    max_angle = std::fmax(max_angle, hi);
    min_q = std::fmin(min_q, q);
    sum_q += q;
    if (lo >= 0) ++hist[std::min(5, static_cast<int>(lo / 10))];
    for (int i = 0; i < 3; ++i) {
      const uint32_t ref = GDMR_EDGE_REF(t, uint32_t(i)), tw = m.tri_n[3 * t + i];
      if (m.tri_seg[3 * t + i] != GDMR_NONE && (tw == GDMR_NONE || ref < tw || m.seg(tw) == GDMR_NONE))
        ++subsegments;
    }
  }
  const double mean_q = m.num_triangles() ? sum_q / m.num_triangles() : inf;

  TextFile f(path);
  Json j(f);
  j.begin();
  j.str("backend", backend).str("input", input_path);
  j.str("stop", to_string(r.stop)).str("stop_message", r.stop_message).boolean("meets_bounds", meets_bounds(r));

  j.begin("options");
  j.boolean("quality", o.quality).real("min_angle_deg", o.min_angle_deg).real("max_area", o.max_area);
  j.boolean("regional_areas", o.regional_areas).boolean("concentric_shells", o.concentric_shells);
  j.boolean("off_centres", o.off_centres).boolean("star_search", o.star_search_on());
  j.boolean("diametral_lenses", o.diametral_lenses);
  j.boolean("graded_order", o.graded()).boolean("coarsen", o.coarsen_on());
  j.real("shell_angle_deg", o.shell_angle_deg).integer("no_boundary_steiner", o.no_boundary_steiner);
  j.integer("max_steiner", o.max_steiner).integer("max_iterations", o.max_iterations);
  j.real("mean_quality_stop", o.mean_quality_stop);
  j.end();

  j.begin("counts");
  j.integer("vertices", m.num_vertices()).integer("triangles", m.num_triangles());
  j.integer("steiner_points", m.num_steiner()).integer("inserted", r.steiner_points);
  j.integer("input_vertices", m.num_input_vertices).integer("input_segments", m.segments.size());
  j.integer("subsegments", subsegments).integer("exempt_triangles", r.exempt_triangles);
  j.end();

  j.begin("quality");
  j.real("min_angle_deg", min_angle).real("max_angle_deg", max_angle);
  j.real("mean_quality", mean_q).real("min_quality", min_q);
  j.integer("histogram_bin_deg", 10);
  j.begin("min_angle_histogram", '[');
  for (uint64_t h : hist) j.integer(nullptr, h);
  j.end(']');
  j.end();

  j.begin("coarsen");
  j.boolean("ran", r.coarsen.ran).integer("removed", r.coarsen.removed).integer("collapsed", r.coarsen.collapsed);
  j.integer("triangles_before", r.coarsen.triangles_before).integer("triangles_after", r.coarsen.triangles_after);
  j.integer("sweeps", r.coarsen.sweeps).real("seconds", r.coarsen.seconds);
  j.end();

  j.begin("census");
  census(j, "initial", r.initial);
  census(j, "final", r.final);
  j.end();

  j.begin("seconds");
  j.real("read", seconds_read).real("triangulate", seconds_triangulate);
  j.real("classify", r.seconds_classify).real("select", r.seconds_select);
  j.real("insert", r.seconds_insert).real("flip", r.seconds_flip).real("resident", r.seconds_resident);
  j.real("refine", r.seconds_total).real("write", seconds_write);
  j.end();

  j.integer("iterations", r.iterations);
  j.integer("resident_submits", r.resident_submits);
  j.begin("per_iteration", '[');
  for (const IterationStats& it : r.per_iteration) {
    j.begin();
    j.integer("iteration", it.iteration).boolean("segment_phase", it.segment_phase);
    j.integer("candidates", it.candidates).integer("winners", it.winners).integer("flips", it.flips);
    j.integer("triangles", it.triangles).integer("poor", it.poor).integer("poor_area", it.poor_area);
    j.real("worst_ratio", it.worst_ratio);
    j.real("seconds_classify", it.seconds_classify).real("seconds_select", it.seconds_select);
    j.real("seconds_insert", it.seconds_insert).real("seconds_flip", it.seconds_flip);
    j.boolean("resident", it.resident).real("seconds_resident", it.seconds_resident);
    j.end();
  }
  j.end(']');
  j.end();
  f.put('\n');
  f.close();
}

}  // namespace gdmr
