// The paper's Tables 1 and 2 on gdmr's serial reference: for each of the six benchmark domains, the initial
// triangulation (count, mean quality) and the refined mesh (count, serial time), with concentric shells off
// (Table 1) and on (Table 2), under two stop criteria:
//   paper: the paper's "no poor triangle left, or average quality 0.8" -- poor meaning a smallest angle below
//          20.7 degrees (the paper does not give its angle bound; 20.7 is Ruppert's classic guarantee and CGAL's
//          default), and average quality meaning the mean of TriangleShape::quality = 4 sqrt(3) A / sum l^2
//          (the paper does not define its measure either);
//   q30:   Triangle's -q30, no mean-quality stop.
// No area bound in either. Time is the median over repeated runs of building the Refiner and running it
// (triangulation timed separately), in milliseconds.
//
//   bench_paper_table [--assets DIR] [--csv out.csv] [--png-dir DIR] [--min-seconds S]
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_common.h"
#include "check/checker.h"
#include "check/quality_stats.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "io/svg_writer.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr::bench {
namespace {

struct Domain {
  const char* file;  // assets/<file>.poly
  const char* name;  // the paper's name
  // The paper's own figures (Tables 1 and 2: final triangles, serial ms), for side-by-side reading only.
  int paper_final_off, paper_final_on;
  double paper_ms_off, paper_ms_on, paper_initial_quality;
  int paper_initial_triangles;
};

constexpr Domain kDomains[] = {
    {"plate_with_hole", "Plate with Hole", 4847, 3560, 6550, 2850, 0.415, 12},
    {"airfoil", "Airfoil", 22690, 20165, 145800, 99825, 0.0824, 65},
    {"africa_coarse", "Africa", 2097, 286, 674, 25, 0.4251, 54},
    {"guitar", "Guitar", 350, 253, 25, 12, 0.5905, 152},
    {"key", "Key", 460, 3459, 37, 2025, 0.5608, 55},
    {"lake_superior_coarse", "Lake Superior", 7734, 8786, 9700, 12013, 0.3405, 322},
};

struct Config {
  const char* stop;  // "paper" or "q30"
  bool shells;
};
constexpr Config kConfigs[] = {{"paper", false}, {"paper", true}, {"q30", false}, {"q30", true}};

RefineOptions options_for(const Config& c) {
  RefineOptions o;
  o.quality = true;
  o.concentric_shells = c.shells;
  if (std::string(c.stop) == "paper") {
    o.min_angle_deg = 20.7;
    o.mean_quality_stop = 0.8;
  } else {
    o.min_angle_deg = 30;
  }
  return o;
}

struct Outcome {
  RefineReport report;
  Mesh mesh;
  double median_ms = 0;
  int runs = 0;
};

// Refines copies of the same initial mesh until at least `min_seconds` have been spent (3 runs at least, 200 at
// most) so millisecond-sized runs get a stable median.
Outcome refine_timed(const Mesh& initial, const RefineOptions& opt, double min_seconds) {
  Outcome out;
  std::vector<double> ms;
  double spent = 0;
  while ((out.runs < 3 || spent < min_seconds) && out.runs < 200) {
    Mesh m = initial;
    const auto t = Clock::now();
    auto backend = make_cpu_backend();
    Refiner r(*backend, m, opt);
    out.report = r.run();
    const double s = seconds_since(t);
    ms.push_back(1e3 * s);
    spent += s;
    ++out.runs;
    if (out.runs == 1) out.mesh = std::move(m);
  }
  out.median_ms = median(ms);
  return out;
}

int main_impl(int argc, char** argv) {
  std::string assets = GDMR_ASSETS_DIR, csv, png_dir;
  double min_seconds = 0.5;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "usage: bench_paper_table [--assets DIR] [--csv PATH] [--png-dir DIR] [--min-seconds S]\n");
      return 2;
    }
    if (k == "--assets")
      assets = argv[++i];
    else if (k == "--csv")
      csv = argv[++i];
    else if (k == "--png-dir")
      png_dir = argv[++i];
    else if (k == "--min-seconds")
      min_seconds = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "unknown flag %s\n", k.c_str());
      return 2;
    }
  }

  std::printf(
      "| domain | stop | shells | initial triangles | initial mean quality | final triangles | final mean quality | "
      "min angle | stop reason | iterations | refine ms (median) | runs | check | paper final | paper ms |\n"
      "|---|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---|---:|---:|\n");
  int failures = 0;
  for (const Domain& d : kDomains) {
    Pslg pslg = read_pslg(assets + "/" + d.file + ".poly");
    std::vector<std::string> warnings;
    validate_pslg(pslg, warnings);
    const auto t = Clock::now();
    const InitialTriangulation init = triangulate(pslg, {});
    const double tri_ms = 1e3 * seconds_since(t);
    const QualityStats iq = quality_stats(init.mesh);

    for (const Config& c : kConfigs) {
      const RefineOptions opt = options_for(c);
      const Outcome o = refine_timed(init.mesh, opt, min_seconds);
      const QualityStats fq = quality_stats(o.mesh);
      // Checker (not timed): topology, Delaunay, conformity, area; the angle bound only when refinement
      // converged (a mean-quality stop leaves poor triangles by design).
      CheckOptions co;
      co.expected_area = init.domain_area;
      co.pslg = &pslg;
      if (o.report.stop == StopReason::kConverged) co.min_angle_deg = opt.min_angle_deg;
      const CheckReport cr = check_mesh(o.mesh, co);
      if (!cr.ok) {
        ++failures;
        std::fprintf(stderr, "%s %s shells=%d: checker: %s\n", d.file, c.stop, c.shells, cr.summary().c_str());
      }
      const int paper_final = c.shells ? d.paper_final_on : d.paper_final_off;
      const double paper_ms = c.shells ? d.paper_ms_on : d.paper_ms_off;
      std::printf("| %s | %s | %s | %u | %.4f | %u | %.4f | %.2f | %s | %u | %.3f | %d | %s | %d | %g |\n", d.name,
                  c.stop, c.shells ? "on" : "off", init.mesh.num_triangles(), iq.mean_quality, o.mesh.num_triangles(),
                  fq.mean_quality, fq.min_angle_deg, to_string(o.report.stop), o.report.iterations, o.median_ms, o.runs,
                  cr.ok ? "ok" : "FAILED", paper_final, paper_ms);
      std::fflush(stdout);
      if (!csv.empty()) {
        append_csv(csv,
                   "domain,file,stop,shells,initial_triangles,initial_mean_quality,triangulate_ms,final_triangles,"
                   "final_mean_quality,min_angle,stop_reason,iterations,steiner,refine_ms_median,runs,check,"
                   "paper_initial_triangles,paper_initial_quality,paper_final_triangles,paper_serial_ms,machine",
                   csv_field(d.name) + "," + d.file + "," + c.stop + "," + (c.shells ? "1" : "0") + "," +
                       std::to_string(init.mesh.num_triangles()) + "," + sci(iq.mean_quality) + "," + sci(tri_ms) +
                       "," + std::to_string(o.mesh.num_triangles()) + "," + sci(fq.mean_quality) + "," +
                       sci(fq.min_angle_deg) + "," + to_string(o.report.stop) + "," +
                       std::to_string(o.report.iterations) + "," + std::to_string(o.report.steiner_points) + "," +
                       sci(o.median_ms) + "," + std::to_string(o.runs) + "," + (cr.ok ? "ok" : "FAILED") + "," +
                       std::to_string(d.paper_initial_triangles) + "," + sci(d.paper_initial_quality) + "," +
                       std::to_string(paper_final) + "," + sci(paper_ms) + "," + csv_field(machine_name()));
      }
      if (!png_dir.empty()) {
        SvgOptions so;
        so.width_px = 900;
        write_png(png_dir + "/" + d.file + "_" + c.stop + (c.shells ? "_shells" : "_noshells") + ".png", o.mesh, so);
      }
    }
  }
  return failures ? 1 : 0;
}

}  // namespace
}  // namespace gdmr::bench

int main(int argc, char** argv) {
  try {
    return gdmr::bench::main_impl(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_paper_table: %s\n", e.what());
    return 1;
  }
}
