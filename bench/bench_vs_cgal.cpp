// gdmr's serial reference end to end (read -> validate -> triangulate -> refine) against CGAL's 2D mesher
// (insert constraints -> Delaunay_mesher_2) on one input, bounds and machine, in one process.
//
//   bench_vs_cgal --input assets/lake_superior.poly --angle 30 --area 0.13 [--cgal-angle 30] [--cgal-edge L]
//                 [--no-shells] [--match-count] [--repeat N] [--csv out.csv] [--iter-csv iters.csv] [--label name]
//
// --match-count: instead of the equilateral edge of the area bound, CGAL's edge bound is rescaled (untimed pilot
// runs, count ~ 1/edge^2) until CGAL's mesh has gdmr's triangle count within 2%, so both produce the same output
// size and the totals compare directly.
// Prints one markdown table row (the header with --header) and appends a CSV row. Both meshes are measured by
// the same code (check/quality_stats on CGAL's output converted to a gdmr Mesh). gdmr's mesh then goes through
// check_mesh (not timed). See docs/BENCHMARKS.md for why the two size criteria differ (area vs edge length).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_common.h"
#include "cgal_mesher.h"
#include "check/checker.h"
#include "check/quality_stats.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr::bench {
namespace {

struct Args {
  std::string input = "assets/lake_superior.poly";
  double angle = 30, cgal_angle = -1, area = -1, cgal_edge = -1;
  bool shells = true, header = false, skip_cgal = false, skip_check = false, match_count = false;
  bool cgal_edge_given = false;
  int repeat = 1;
  double cgal_limit_s = 300;
  std::string csv, iter_csv, label;
};

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "%s\nusage: bench_vs_cgal --input F.poly --angle DEG --area A [--cgal-angle DEG] [--cgal-edge L]\n"
               "       [--no-shells] [--match-count] [--repeat N] [--cgal-limit-s S] [--skip-cgal] [--skip-check]\n"
               "       [--csv PATH] [--iter-csv PATH] [--label NAME] [--header]\n",
               why);
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + k).c_str());
      return argv[++i];
    };
    if (k == "--input")
      a.input = val();
    else if (k == "--angle")
      a.angle = std::atof(val().c_str());
    else if (k == "--cgal-angle")
      a.cgal_angle = std::atof(val().c_str());
    else if (k == "--area")
      a.area = std::atof(val().c_str());
    else if (k == "--cgal-edge")
      a.cgal_edge = std::atof(val().c_str());
    else if (k == "--no-shells")
      a.shells = false;
    else if (k == "--match-count")
      a.match_count = true;
    else if (k == "--repeat")
      a.repeat = std::max(1, std::atoi(val().c_str()));
    else if (k == "--cgal-limit-s")
      a.cgal_limit_s = std::atof(val().c_str());
    else if (k == "--skip-cgal")
      a.skip_cgal = true;
    else if (k == "--skip-check")
      a.skip_check = true;
    else if (k == "--csv")
      a.csv = val();
    else if (k == "--iter-csv")
      a.iter_csv = val();
    else if (k == "--label")
      a.label = val();
    else if (k == "--header")
      a.header = true;
    else
      usage(("unknown flag " + k).c_str());
  }
  if (a.cgal_angle < 0) a.cgal_angle = a.angle;
  a.cgal_edge_given = a.cgal_edge >= 0;
  if (!a.cgal_edge_given) a.cgal_edge = equilateral_edge(a.area);
  if (a.label.empty()) a.label = a.input;
  return a;
}

// One phase's wall and thread-CPU seconds.
struct Phase {
  double wall = 0, cpu = 0;
  static Phase of(const Stopwatch& w) { return {w.wall(), w.cpu()}; }
};

struct GdmrRun {
  Phase read, validate, triangulate, refine, total;
  InitialTriangulation init;  // init.mesh is the refined mesh after run()
  Pslg pslg;
  RefineReport report;
};

GdmrRun run_gdmr(const Args& a) {
  GdmrRun g;
  const Stopwatch all;
  Stopwatch w;
  g.pslg = read_pslg(a.input);
  g.read = Phase::of(w);
  w = Stopwatch();
  std::vector<std::string> warnings;
  validate_pslg(g.pslg, warnings);
  g.validate = Phase::of(w);
  w = Stopwatch();
  g.init = triangulate(g.pslg, {});
  g.triangulate = Phase::of(w);
  w = Stopwatch();
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = a.angle;
  opt.max_area = a.area;
  opt.concentric_shells = a.shells;
  auto backend = make_cpu_backend();
  Refiner r(*backend, g.init.mesh, opt);
  g.report = r.run();
  g.refine = Phase::of(w);
  g.total = Phase::of(all);
  return g;
}

void write_iterations(const std::string& path, const std::string& label, const RefineReport& rep) {
  const std::string header =
      "label,iteration,segment_phase,candidates,winners,flips,triangles,poor,worst_ratio,"
      "seconds_classify,seconds_select,seconds_insert,seconds_flip";
  for (const IterationStats& it : rep.per_iteration)
    append_csv(path, header,
               csv_field(label) + "," + std::to_string(it.iteration) + "," + (it.segment_phase ? "1" : "0") + "," +
                   std::to_string(it.candidates) + "," + std::to_string(it.winners) + "," + std::to_string(it.flips) +
                   "," + std::to_string(it.triangles) + "," + std::to_string(it.poor) + "," + sci(it.worst_ratio) +
                   "," + sci(it.seconds_classify) + "," + sci(it.seconds_select) + "," + sci(it.seconds_insert) + "," +
                   sci(it.seconds_flip));
}

double min_of(const std::vector<double>& v) { return v.empty() ? 0 : *std::min_element(v.begin(), v.end()); }

int main_impl(int argc, char** argv) {
  const Args a = parse(argc, argv);
  const double load_before = load_average();

  // gdmr and CGAL alternate (gdmr, CGAL, gdmr, CGAL, ...) so that both see the same background load on a shared
  // machine; CGAL's untimed pilot runs for --match-count come after gdmr's first run, whose count they match.
  std::vector<double> g_cpu, g_wall, c_cpu, c_wall;
  GdmrRun g;
  CgalMeshResult c;
  CgalMeshOptions co;
  co.min_angle_deg = a.cgal_angle;
  co.max_edge = a.cgal_edge;
  co.time_limit_s = a.cgal_limit_s;
  bool cgal_stopped = false;
  for (int i = 0; i < a.repeat; ++i) {
    g = run_gdmr(a);
    g_cpu.push_back(g.total.cpu);
    g_wall.push_back(g.total.wall);
    if (a.skip_cgal || cgal_stopped) continue;
    if (i == 0 && a.match_count && co.max_edge > 0) {
      const double want = g.init.mesh.num_triangles();
      for (int pilot = 0; pilot < 4; ++pilot) {
        const CgalMeshResult p = cgal_mesh(g.pslg, co);
        if (!p.finished || std::fabs(p.triangles / want - 1) < 0.02) break;
        co.max_edge *= std::sqrt(p.triangles / want);  // triangle count ~ 1 / edge^2
      }
    }
    c = cgal_mesh(g.pslg, co);  // the validated PSLG gdmr meshed, so both see the same input
    c_cpu.push_back(c.cpu_insert + c.cpu_mesh);
    c_wall.push_back(c.seconds_insert + c.seconds_mesh);
    cgal_stopped = !c.finished;  // no point repeating a run that hit the limit
  }
  const double cgal_edge = co.max_edge;

  // Measured after the timed runs, by the same code for both meshes.
  const QualityStats gq = quality_stats(g.init.mesh);
  const QualityStats cq = a.skip_cgal ? QualityStats{} : quality_stats(c.mesh);
  std::string check = "skipped";
  if (!a.skip_check) {
    CheckOptions ko;
    ko.min_angle_deg = a.angle;
    ko.small_angle_deg = 60;
    ko.max_area = a.area;
    ko.expected_area = g.init.domain_area;
    ko.pslg = &g.pslg;
    const CheckReport cr = check_mesh(g.init.mesh, ko);
    check = cr.ok ? "ok" : "FAILED(" + std::to_string(cr.num_errors) + ")";
    if (!cr.ok) std::fprintf(stderr, "checker: %s\n", cr.summary().c_str());
  }
  if (!a.iter_csv.empty()) write_iterations(a.iter_csv, a.label, g.report);
  const double load_after = load_average();

  // Medians over the repeats; the ratios use CPU time (see bench_common.h).
  const double gc = median(g_cpu), gw = median(g_wall), cc = median(c_cpu), cw = median(c_wall);
  const uint32_t gt = g.init.mesh.num_triangles();
  const double g_tps = gt / gc, c_tps = cc > 0 ? c.triangles / cc : 0;
  const double ratio = cc > 0 ? gc / cc : 0;
  const double per_tri_ratio = g_tps > 0 && c_tps > 0 ? c_tps / g_tps : 0;  // (gdmr s/triangle) / (CGAL s/tri)

  if (a.header) {
    std::printf(
        "| input | angle gdmr / CGAL | area / CGAL edge | gdmr triangles | gdmr CPU s (wall) | gdmr Mtri/s | "
        "gdmr min angle | CGAL triangles | CGAL CPU s (wall) | CGAL Mtri/s | CGAL min angle | time gdmr/CGAL | "
        "per-triangle gdmr/CGAL | check |\n"
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  }
  const std::string cgal_note = a.skip_cgal ? " (skipped)" : c.finished ? "" : " (" + c.status + ")";
  std::printf(
      "| %s | %g / %g | %g / %.4g | %u | %.3f (%.3f) | %.3f | %.2f | %llu | %.3f (%.3f) | %.3f | %.2f%s | "
      "%.2f | %.2f | %s |\n",
      a.label.c_str(), a.angle, a.cgal_angle, a.area, cgal_edge, gt, gc, gw, g_tps * 1e-6, gq.min_angle_deg,
      static_cast<unsigned long long>(c.triangles), cc, cw, c_tps * 1e-6, cq.min_angle_deg, cgal_note.c_str(), ratio,
      per_tri_ratio, check.c_str());
  std::fflush(stdout);

  if (!a.csv.empty()) {
    const std::string header =
        "label,input,shells,angle_deg,cgal_angle_deg,area,cgal_edge,cgal_sizing,repeat,"
        "gdmr_cpu_s,gdmr_cpu_min_s,gdmr_wall_s,gdmr_read_cpu_s,gdmr_validate_cpu_s,gdmr_triangulate_cpu_s,gdmr_refine_"
        "cpu_s,"
        "gdmr_classify_wall_s,gdmr_select_wall_s,gdmr_insert_wall_s,gdmr_flip_wall_s,gdmr_iterations,gdmr_stop,"
        "gdmr_triangles,gdmr_vertices,gdmr_min_angle,gdmr_mean_quality,gdmr_max_area,gdmr_exempt,gdmr_check,"
        "cgal_cpu_s,cgal_cpu_min_s,cgal_wall_s,cgal_insert_cpu_s,cgal_mesh_cpu_s,cgal_status,cgal_triangles,cgal_"
        "vertices,"
        "cgal_min_angle,cgal_mean_quality,cgal_max_area,gdmr_tri_per_cpu_s,cgal_tri_per_cpu_s,time_ratio,"
        "per_triangle_ratio,load_before,load_after,machine";
    const RefineReport& rp = g.report;
    const std::string sizing = a.match_count ? "matched-count" : a.cgal_edge_given ? "given" : "equilateral";
    const std::string row =
        csv_field(a.label) + "," + csv_field(a.input) + "," + (a.shells ? "1" : "0") + "," + sci(a.angle) + "," +
        sci(a.cgal_angle) + "," + sci(a.area) + "," + sci(cgal_edge) + "," + sizing + "," + std::to_string(a.repeat) +
        "," + sci(gc) + "," + sci(min_of(g_cpu)) + "," + sci(gw) + "," + sci(g.read.cpu) + "," + sci(g.validate.cpu) +
        "," + sci(g.triangulate.cpu) + "," + sci(g.refine.cpu) + "," + sci(rp.seconds_classify) + "," +
        sci(rp.seconds_select) + "," + sci(rp.seconds_insert) + "," + sci(rp.seconds_flip) + "," +
        std::to_string(rp.iterations) + "," + to_string(rp.stop) + "," + std::to_string(gt) + "," +
        std::to_string(g.init.mesh.num_vertices()) + "," + sci(gq.min_angle_deg) + "," + sci(gq.mean_quality) + "," +
        sci(gq.max_area) + "," + std::to_string(rp.exempt_triangles) + "," + check + "," + sci(cc) + "," +
        sci(min_of(c_cpu)) + "," + sci(cw) + "," + sci(c.cpu_insert) + "," + sci(c.cpu_mesh) + "," +
        (a.skip_cgal ? "skipped" : c.status) + "," + std::to_string(c.triangles) + "," + std::to_string(c.vertices) +
        "," + sci(cq.min_angle_deg) + "," + sci(cq.mean_quality) + "," + sci(cq.max_area) + "," + sci(g_tps) + "," +
        sci(c_tps) + "," + sci(ratio) + "," + sci(per_tri_ratio) + "," + sci(load_before) + "," + sci(load_after) +
        "," + csv_field(machine_name());
    append_csv(a.csv, header, row);
  }
  return check.rfind("FAILED", 0) == 0 ? 1 : 0;
}

}  // namespace
}  // namespace gdmr::bench

int main(int argc, char** argv) {
  try {
    return gdmr::bench::main_impl(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_vs_cgal: %s\n", e.what());
    return 1;
  }
}
