// The checker and the quality statistics on several threads: a real refined mesh (Lake Superior, coarse, -q30 on
// the serial backend: ~200k triangles, four chunks of check/parallel_chunks.h) must give the same report, bit for
// bit, on 1, 3 and 4 threads, whole or broken, and the messages of a broken one must come out in the serial order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "backend_params.h"
#include "check/checker.h"
#include "check/parallel_chunks.h"
#include "check/quality_stats.h"
#include "io/poly_reader.h"

namespace gdmr {
namespace {

struct Refined {
  Pslg pslg;
  InitialTriangulation init;
  RefineOptions opt;
};

// Built once: refining takes longer than all the checks below together.
const Refined& lake() {
  static const Refined r = [] {
    Refined x;
    x.pslg = read_pslg(std::string(GDMR_ASSETS_DIR) + "/lake_superior_coarse.poly");
    x.init = triangulate(x.pslg, {});
    x.opt.quality = true;
    x.opt.min_angle_deg = 30;
    x.opt.max_area = 0.6;  // km^2: about 210k triangles
    const RefineReport rep = refine_on("cpu", x.init.mesh, x.opt);
    EXPECT_EQ(rep.stop, StopReason::kConverged) << rep.stop_message;
    return x;
  }();
  return r;
}

CheckOptions threaded(CheckOptions o, unsigned threads) {
  o.threads = threads;
  o.parallel_min_triangles = 0;  // thread even a mesh of a few chunks
  return o;
}

// Equal as values, doubles bit for bit: chunks are fixed, so the thread count changes nothing.
void expect_same(const CheckReport& a, const CheckReport& b) {
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.num_errors, b.num_errors);
  EXPECT_EQ(a.exempt_triangles, b.exempt_triangles);
  EXPECT_EQ(a.errors, b.errors);
  EXPECT_EQ(a.min_angle_deg, b.min_angle_deg);
  EXPECT_EQ(a.max_angle_deg, b.max_angle_deg);
  EXPECT_EQ(a.max_radius_edge, b.max_radius_edge);
  EXPECT_EQ(a.mean_quality, b.mean_quality);
  EXPECT_EQ(a.area, b.area);
  EXPECT_EQ(a.min_area, b.min_area);
  EXPECT_EQ(a.max_area_found, b.max_area_found);
}

TEST(CheckerThreads, RefinedMeshSameReportOn1And4Threads) {
  const Refined& r = lake();
  const Mesh& m = r.init.mesh;
  ASSERT_GE(m.num_triangles(), 150000u);
  ASSERT_LE(m.num_triangles(), 300000u);
  ASSERT_GE(num_chunks(m.num_triangles()), 3u);
  const CheckOptions o = converged_checks(r.pslg, r.init, r.opt);
  ASSERT_FALSE(r.pslg.holes.empty());  // the islands: holes() runs chunked too
  const CheckReport one = check_mesh(m, threaded(o, 1));
  EXPECT_TRUE(one.ok) << one.summary();
  EXPECT_NEAR(one.area, r.init.domain_area, 1e-9 * r.init.domain_area);
  EXPECT_GE(one.min_angle_deg, 30 - 1e-9);
  for (unsigned t : {4u, 3u, 0u}) {
    SCOPED_TRACE("threads " + std::to_string(t));
    expect_same(one, check_mesh(m, threaded(o, t)));
  }
  // The default threshold (100k triangles) threads this mesh; below it the same chunks run on one thread.
  CheckOptions serial = o;
  serial.parallel_min_triangles = m.num_triangles() + 1;
  serial.threads = 4;
  expect_same(one, check_mesh(m, serial));
  expect_same(one, check_mesh(m, o));
}

// One triangle turned clockwise (two of its vertices swapped) and one neighbour link cut, in different chunks, plus
// enough clockwise triangles in every chunk to pass max_messages: the same messages, counts and order on 1 and 4
// threads, the first ones those of the lowest triangle ids, as a serial scan finds them.
TEST(CheckerThreads, BrokenMeshSameMessagesOn1And4Threads) {
  const Refined& r = lake();
  Mesh m = r.init.mesh;
  const uint32_t nt = m.num_triangles();
  const uint32_t flipped = nt / 3, cut = 2 * nt / 3;
  ASSERT_NE(flipped / kCheckChunk, cut / kCheckChunk);
  std::swap(m.tri_v[3 * flipped], m.tri_v[3 * flipped + 1]);
  ASSERT_NE(m.tri_n[3 * cut + 1], GDMR_NONE);
  m.tri_n[3 * cut + 1] = GDMR_NONE;
  const CheckOptions o = converged_checks(r.pslg, r.init, r.opt);

  const CheckReport one = check_mesh(m, threaded(o, 1));
  EXPECT_FALSE(one.ok);
  const std::string flip_msg = "triangle " + std::to_string(flipped) + " (";
  const std::string cut_msg = "edge 1 of triangle " + std::to_string(cut) + " (";
  auto find = [&](const CheckReport& rep, const std::string& what) {
    for (size_t i = 0; i < rep.errors.size(); ++i)
      if (rep.errors[i].rfind(what, 0) == 0) return static_cast<long>(i);
    return -1L;
  };
  ASSERT_GE(find(one, flip_msg), 0) << one.summary();
  ASSERT_GE(find(one, cut_msg), 0) << one.summary();
  EXPECT_NE(one.errors[find(one, flip_msg)].find("clockwise"), std::string::npos) << one.summary();
  EXPECT_NE(one.errors[find(one, cut_msg)].find("no neighbour"), std::string::npos) << one.summary();
  EXPECT_LE(one.errors.size(), o.max_messages);
  for (unsigned t : {4u, 3u, 2u}) {
    SCOPED_TRACE("threads " + std::to_string(t));
    expect_same(one, check_mesh(m, threaded(o, t)));
  }

  // 40 more clockwise triangles spread over all the chunks: 20 messages kept of many more counted.
  std::vector<uint32_t> more;
  for (uint32_t k = 1; k <= 40; ++k) more.push_back(static_cast<uint32_t>(uint64_t{nt} * k / 41));
  for (uint32_t t : more)
    if (t != flipped && t != cut) std::swap(m.tri_v[3 * t], m.tri_v[3 * t + 1]);
  const CheckReport one_more = check_mesh(m, threaded(o, 1));
  EXPECT_GT(one_more.num_errors, 40u);
  ASSERT_EQ(one_more.errors.size(), o.max_messages);
  // Triangle errors come first, in triangle order (the lowest flipped one leads).
  EXPECT_EQ(one_more.errors[0].rfind("triangle " + std::to_string(more[0]) + " (", 0), 0u) << one_more.summary();
  for (unsigned t : {4u, 3u}) {
    SCOPED_TRACE("threads " + std::to_string(t));
    expect_same(one_more, check_mesh(m, threaded(o, t)));
  }
  // All messages, not just the first 20: the chunks' lists concatenate in order.
  CheckOptions all = o;
  all.max_messages = 100000;
  const CheckReport every = check_mesh(m, threaded(all, 1));
  EXPECT_EQ(every.errors.size(), every.num_errors);
  EXPECT_EQ(every.num_errors, one_more.num_errors);
  EXPECT_TRUE(std::equal(one_more.errors.begin(), one_more.errors.end(), every.errors.begin()));
  expect_same(every, check_mesh(m, threaded(all, 4)));
}

// A mesh far from 1 is checked as a scaled copy (check/scaled_check.h): the thread options travel with it.
TEST(CheckerThreads, ScaledFrameSameReportOn1And4Threads) {
  const Refined& r = lake();
  const double s = std::ldexp(1.0, -700);
  Mesh m = r.init.mesh;
  for (Vec2& p : m.points) p = {p.x * s, p.y * s};
  Pslg pslg = r.pslg;
  for (Vec2& p : pslg.points) p = {p.x * s, p.y * s};
  for (Hole& h : pslg.holes) h.p = {h.p.x * s, h.p.y * s};
  CheckOptions o;
  o.pslg = &pslg;
  o.min_angle_deg = 30;
  std::swap(m.tri_v[3 * 1000], m.tri_v[3 * 1000 + 1]);
  const CheckReport one = check_mesh(m, threaded(o, 1));
  EXPECT_FALSE(one.ok);
  ASSERT_FALSE(one.errors.empty());
  EXPECT_NE(one.errors[0].find("scaled by 2^"), std::string::npos) << one.summary();
  expect_same(one, check_mesh(m, threaded(o, 4)));
  const QualityStats q1 = quality_stats(m, 1, 0), q4 = quality_stats(m, 4, 0);
  EXPECT_EQ(q1.triangles, q4.triangles);
  EXPECT_EQ(q1.total_area, q4.total_area);
  EXPECT_EQ(q1.shortest_edge, q4.shortest_edge);
}

TEST(QualityStatsThreads, SameStatsOn1And4Threads) {
  const Mesh& m = lake().init.mesh;
  const QualityStats a = quality_stats(m, 1, 0);
  EXPECT_EQ(a.triangles, m.num_triangles());
  EXPECT_GE(a.min_angle_deg, 30 - 1e-9);
  for (unsigned t : {4u, 3u, 0u}) {
    SCOPED_TRACE("threads " + std::to_string(t));
    const QualityStats b = quality_stats(m, t, 0);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.min_angle_deg, b.min_angle_deg);
    EXPECT_EQ(a.max_angle_deg, b.max_angle_deg);
    EXPECT_EQ(a.mean_quality, b.mean_quality);
    EXPECT_EQ(a.min_quality, b.min_quality);
    EXPECT_EQ(a.max_radius_edge, b.max_radius_edge);
    EXPECT_EQ(a.min_area, b.min_area);
    EXPECT_EQ(a.max_area, b.max_area);
    EXPECT_EQ(a.total_area, b.total_area);
    EXPECT_EQ(a.shortest_edge, b.shortest_edge);
    EXPECT_EQ(a.longest_edge, b.longest_edge);
    EXPECT_EQ(a.shortest_altitude, b.shortest_altitude);
    EXPECT_EQ(a.max_aspect_ratio, b.max_aspect_ratio);
    EXPECT_EQ(a.angle_histogram, b.angle_histogram);
    EXPECT_EQ(a.min_angle_histogram, b.min_angle_histogram);
    EXPECT_EQ(a.aspect_histogram, b.aspect_histogram);
  }
  // The statistics and the checker measure the same triangles the same way.
  const CheckReport c = check_mesh(m, CheckOptions{});
  EXPECT_EQ(c.min_angle_deg, a.min_angle_deg);
  EXPECT_NEAR(c.area, a.total_area, 1e-12 * a.total_area);
  EXPECT_NEAR(c.mean_quality, a.mean_quality, 1e-12);
}

}  // namespace
}  // namespace gdmr
