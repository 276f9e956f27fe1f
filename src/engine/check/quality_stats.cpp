#include "check/quality_stats.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "check/parallel_chunks.h"
#include "check/scaled_check.h"
#include "core/geometry.h"

namespace gdmr {
namespace {

// The three angles (degrees) of a triangle with squared edge lengths l2; angle k is at vertex k, opposite edge
// k+1. At a zero-length edge the law of cosines is undefined for the two angles at its ends; they share what the
// defined angles leave of 180 degrees, so the histogram still gets three angles that sum to 180.
void angles_of(const TriangleShape& s, double out[3]) {
  int missing = 0;
  double defined = 0;
  for (int k = 0; k < 3; ++k) {
    const double o = s.l2[(k + 1) % 3], p = s.l2[k], q = s.l2[(k + 2) % 3];
    if (p > 0 && q > 0) {
      out[k] = angle_deg(o, p, q);
      defined += out[k];
    } else {
      out[k] = -1;
      ++missing;
    }
  }
  if (missing > 0)
    for (int k = 0; k < 3; ++k)
      if (out[k] < 0) out[k] = std::max(0.0, 180.0 - defined) / missing;
}

// A ratio equal to a bin's upper limit belongs to that bin, as in Triangle.
int aspect_bin(double r) {
  for (int i = 0; i < 15; ++i)
    if (r <= kAspectBinUpper[i]) return i;
  return 15;
}

}  // namespace

int angle_bin(double deg) {
  const int b = static_cast<int>(std::floor((deg + 1e-9) / 10.0));
  return std::clamp(b, 0, 17);
}

namespace {

// One chunk's share: the statistics of its triangles, with the sums and squared lengths kept apart.
struct Part {
  QualityStats s;
  double quality_sum = 0;
  CompensatedSum area;  // a million areas of very different sizes would otherwise lose digits the checker's
                        // total-area comparison (relative 1e-9) cares about
  double shortest2 = std::numeric_limits<double>::infinity(), longest2 = 0;
  Part() {
    const double inf = std::numeric_limits<double>::infinity();
    s.min_angle_deg = inf;
    s.max_angle_deg = -inf;
    s.min_quality = inf;
    s.min_area = inf;
    s.max_area = -inf;
    s.shortest_edge = inf;
    s.longest_edge = 0;
    s.shortest_altitude = inf;
  }
};

void measure(const Mesh& m, uint32_t begin, uint32_t end, Part& p) {
  QualityStats& s = p.s;
  const double inf = std::numeric_limits<double>::infinity();
  const uint32_t nv = m.num_vertices();
  for (uint32_t t = begin; t < end; ++t) {
    const uint32_t a = m.tri_v[3 * t], b = m.tri_v[3 * t + 1], c = m.tri_v[3 * t + 2];
    if (a >= nv || b >= nv || c >= nv) continue;
    const TriangleShape sh = shape(m.points[a], m.points[b], m.points[c]);
    ++s.triangles;
    double ang[3];
    angles_of(sh, ang);
    double lo = ang[0], hi = ang[0];
    for (double x : ang) {
      ++s.angle_histogram[angle_bin(x)];
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    ++s.min_angle_histogram[angle_bin(lo)];
    s.min_angle_deg = std::min(s.min_angle_deg, lo);
    s.max_angle_deg = std::max(s.max_angle_deg, hi);

    const double q = sh.quality();
    p.quality_sum += q;
    s.min_quality = std::min(s.min_quality, q);
    s.max_radius_edge = std::max(s.max_radius_edge, sh.area != 0 ? std::sqrt(sh.radius_edge2()) : inf);

    s.min_area = std::min(s.min_area, sh.area);
    s.max_area = std::max(s.max_area, sh.area);
    p.area.add(sh.area);

    const double l_lo = sh.shortest2(), l_hi = sh.longest2();
    p.shortest2 = std::min(p.shortest2, l_lo);
    p.longest2 = std::max(p.longest2, l_hi);
    // Shortest altitude is 2A over the longest edge; aspect ratio = longest / altitude = longest^2 / (2|A|).
    const double abs_area = std::fabs(sh.area);
    const double longest = std::sqrt(l_hi);
    s.shortest_altitude = std::min(s.shortest_altitude, longest > 0 ? 2 * abs_area / longest : 0.0);
    const double aspect = abs_area > 0 ? l_hi / (2 * abs_area) : inf;
    s.max_aspect_ratio = std::max(s.max_aspect_ratio, aspect);
    ++s.aspect_histogram[aspect_bin(aspect)];
  }
}

template <size_t N>
void add_histogram(std::array<uint64_t, N>& to, const std::array<uint64_t, N>& from) {
  for (size_t i = 0; i < N; ++i) to[i] += from[i];
}

}  // namespace

QualityStats quality_stats(const Mesh& m, unsigned threads, size_t parallel_min_triangles) {
  if (std::optional<QualityStats> framed = quality_stats_in_frame(m, threads, parallel_min_triangles))
    return *framed;  // coordinates far from 1
  const uint32_t nt = m.num_triangles();
  std::vector<Part> parts(num_chunks(nt));
  for_each_chunk(nt, check_threads(threads, nt, parallel_min_triangles),
                 [&](size_t k, size_t begin, size_t end) {
                   Part p;  // on the worker's stack: neighbouring chunks share no cache line while they run
                   measure(m, static_cast<uint32_t>(begin), static_cast<uint32_t>(end), p);
                   parts[k] = p;
                 });
  // Merged in chunk order; minima and maxima come out as a serial loop's.
  Part all;
  QualityStats& s = all.s;
  CompensatedSum quality_sum;
  for (const Part& p : parts) {
    const QualityStats& c = p.s;
    s.triangles += c.triangles;
    s.min_angle_deg = std::min(s.min_angle_deg, c.min_angle_deg);
    s.max_angle_deg = std::max(s.max_angle_deg, c.max_angle_deg);
    s.min_quality = std::min(s.min_quality, c.min_quality);
    s.max_radius_edge = std::max(s.max_radius_edge, c.max_radius_edge);
    s.min_area = std::min(s.min_area, c.min_area);
    s.max_area = std::max(s.max_area, c.max_area);
    s.shortest_altitude = std::min(s.shortest_altitude, c.shortest_altitude);
    s.max_aspect_ratio = std::max(s.max_aspect_ratio, c.max_aspect_ratio);
    add_histogram(s.angle_histogram, c.angle_histogram);
    add_histogram(s.min_angle_histogram, c.min_angle_histogram);
    add_histogram(s.aspect_histogram, c.aspect_histogram);
    quality_sum.add(p.quality_sum);
    all.area.add(p.area);
    all.shortest2 = std::min(all.shortest2, p.shortest2);
    all.longest2 = std::max(all.longest2, p.longest2);
  }
  if (s.triangles == 0) return QualityStats{};
  s.mean_quality = quality_sum.value() / static_cast<double>(s.triangles);
  s.total_area = all.area.value();
  s.shortest_edge = std::sqrt(all.shortest2);
  s.longest_edge = std::sqrt(all.longest2);
  return s;
}

namespace {

void appendf(std::string& out, const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  out += buf;
}

std::string aspect_label(int i) {
  char buf[40];
  const double lo = i == 0 ? 1.1547 : kAspectBinUpper[i - 1];
  if (i == 15)
    std::snprintf(buf, sizeof buf, "%6g -         ", lo);
  else
    std::snprintf(buf, sizeof buf, "%6g - %-8g", lo, kAspectBinUpper[i]);
  return buf;
}

// Two columns of histogram rows, the first half of the bins on the left and the rest on the right.
template <size_t N, typename Label>
void two_columns(std::string& out, const std::array<uint64_t, N>& h, Label label) {
  const size_t half = (N + 1) / 2;
  for (size_t r = 0; r < half; ++r) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "  %s: %9llu", label(r).c_str(), static_cast<unsigned long long>(h[r]));
    out += buf;
    if (r + half < N) {
      std::snprintf(buf, sizeof buf, "    |  %s: %9llu", label(r + half).c_str(),
                    static_cast<unsigned long long>(h[r + half]));
      out += buf;
    }
    out += "\n";
  }
}

std::string angle_label(size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%3zu - %3zu degrees", 10 * i, 10 * i + 10);
  return buf;
}

}  // namespace

std::string format_quality_stats(const QualityStats& s) {
  std::string out = "Mesh quality statistics (" + std::to_string(s.triangles) + " triangles):\n\n";
  appendf(out, "  Smallest area:      %12.6g   |  Largest area:         %12.6g\n", s.min_area, s.max_area);
  appendf(out, "  Shortest edge:      %12.6g   |  Longest edge:         %12.6g\n", s.shortest_edge,
          s.longest_edge);
  appendf(out, "  Shortest altitude:  %12.6g   |  Largest aspect ratio: %12.6g\n", s.shortest_altitude,
          s.max_aspect_ratio);
  appendf(out, "  Smallest angle:     %12.6g   |  Largest angle:        %12.6g\n", s.min_angle_deg,
          s.max_angle_deg);
  appendf(out, "  Mean quality:       %12.6g   |  Smallest quality:     %12.6g\n", s.mean_quality, s.min_quality);
  appendf(out, "  Total area:         %12.6g   |  Largest radius-edge:  %12.6g\n", s.total_area,
          s.max_radius_edge);
  out += "\n  Triangle aspect ratio histogram:\n";
  two_columns(out, s.aspect_histogram, [](size_t i) { return aspect_label(static_cast<int>(i)); });
  out += "  (Aspect ratio is longest edge divided by shortest altitude)\n";
  out += "\n  Angle histogram (all three angles of each triangle):\n";
  two_columns(out, s.angle_histogram, angle_label);
  out += "\n  Smallest-angle histogram (one per triangle):\n";
  two_columns(out, s.min_angle_histogram, angle_label);
  return out;
}

}  // namespace gdmr
