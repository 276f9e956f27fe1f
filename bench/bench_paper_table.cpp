// The paper's Tables 1 and 2 on gdmr: for each of the six benchmark domains (bench/paper_domains.h), the initial
// triangulation (count, mean quality) and the refined mesh (count, time), with concentric shells off (Table 1) and
// on (Table 2), under three stop criteria (paper, q30, q30_1m: see paper_domains.h), on each backend asked for.
//
// Time is the median over repeated runs of building the Refiner (upload + initial census) and running it to the
// mesh back in host memory, wall time and the process's CPU time; the initial triangulation is timed apart, and a GPU backend's device and pipelines are
// created once per process (and warmed up by one untimed run) so they are not in any row. Each configuration's
// first mesh goes through the exact checker; the other backends' meshes are compared with it array for array
// (identical is the expected outcome) and checked too when they differ.
//
//   bench_paper_table [--backends cpu,vulkan,cuda] [--stops paper,q30,q30_1m] [--domains key,guitar,...]
//                     [--assets DIR] [--csv PATH] [--png-dir DIR] [--min-seconds S] [--min-seconds-1m S]
//                     [--max-runs-1m N] [--target-triangles N] [--mis host,device]
// A backend that cannot be had (no device, not built) is skipped with a note on stderr. --mis: the independent-set
// modes (host: the paper's greedy selection on the host, the default; device: RefineOptions::device_mis, the claim
// passes on the backend's device); device-mode rows name their backend "vulkan/device-mis" and are compared with the
// first backend's mesh of the same mode.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "api/backend_select.h"
#include "backend_device.h"
#include "bench_common.h"
#include "check/checker.h"
#include "check/quality_stats.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "io/svg_writer.h"
#include "paper_domains.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"

namespace gdmr::bench {
namespace {

constexpr const char* kUsage =
    "usage: bench_paper_table [--backends cpu,vulkan,cuda] [--stops paper,q30,q30_1m] [--domains NAME,...]\n"
    "                         [--assets DIR] [--csv PATH] [--png-dir DIR] [--min-seconds S] [--min-seconds-1m S]\n"
    "                         [--max-runs-1m N] [--target-triangles N] [--mis host,device]\n";

struct Args {
  std::string assets, csv, png_dir;
  std::vector<std::string> backends = {"cpu"};
  std::vector<PaperStop> stops = {PaperStop::kPaper, PaperStop::kQ30, PaperStop::kQ30Million};
  std::vector<const PaperDomain*> domains;
  double min_seconds = 0.5;     // small rows: repeat until this much time was spent (3 runs at least, 200 at most)
  double min_seconds_1m = 1.0;  // million-triangle rows: 1 run at least, max_runs_1m at most
  int max_runs_1m = 3;
  double target_triangles = 1e6;
  std::vector<bool> mis_modes = {false};  // device_mis off (the paper's host MIS) and/or on
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// Returns false (after a message) on a bad command line.
bool parse_args(int argc, char** argv, Args& a) {
  const char* env_assets = std::getenv("GDMR_ASSETS_DIR");
  a.assets = env_assets && *env_assets ? env_assets : GDMR_ASSETS_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: missing value\n%s", k.c_str(), kUsage);
      return false;
    }
    const std::string v = argv[++i];
    if (k == "--assets") {
      a.assets = v;
    } else if (k == "--csv") {
      a.csv = v;
    } else if (k == "--png-dir") {
      a.png_dir = v;
    } else if (k == "--min-seconds") {
      a.min_seconds = std::atof(v.c_str());
    } else if (k == "--min-seconds-1m") {
      a.min_seconds_1m = std::atof(v.c_str());
    } else if (k == "--max-runs-1m") {
      a.max_runs_1m = std::max(1, std::atoi(v.c_str()));
    } else if (k == "--target-triangles") {
      a.target_triangles = std::atof(v.c_str());
      if (!(a.target_triangles >= 10)) {
        std::fprintf(stderr, "--target-triangles: want a count of at least 10, got %s\n", v.c_str());
        return false;
      }
    } else if (k == "--backends") {
      a.backends = split_list(v);
      for (const std::string& b : a.backends)
        if (b != "cpu" && b != "vulkan" && b != "cuda") {
          std::fprintf(stderr, "--backends: unknown backend '%s' (cpu, vulkan, cuda)\n", b.c_str());
          return false;
        }
    } else if (k == "--mis") {
      a.mis_modes.clear();
      for (const std::string& m : split_list(v)) {
        if (m != "host" && m != "device") {
          std::fprintf(stderr, "--mis: unknown mode '%s' (host, device)\n", m.c_str());
          return false;
        }
        a.mis_modes.push_back(m == "device");
      }
      if (a.mis_modes.empty()) a.mis_modes = {false};
    } else if (k == "--stops") {
      a.stops.clear();
      for (const std::string& s : split_list(v)) {
        bool known = false;
        for (PaperStop p : {PaperStop::kPaper, PaperStop::kQ30, PaperStop::kQ30Million})
          if (s == stop_name(p)) a.stops.push_back(p), known = true;
        if (!known) {
          std::fprintf(stderr, "--stops: unknown criterion '%s' (paper, q30, q30_1m)\n", s.c_str());
          return false;
        }
      }
    } else if (k == "--domains") {
      for (const std::string& s : split_list(v)) {
        const PaperDomain* found = nullptr;
        for (const PaperDomain& d : kPaperDomains)
          if (s == d.file) found = &d;
        if (!found) {
          std::fprintf(stderr, "--domains: unknown domain '%s' (the file names in bench/paper_domains.h)\n", s.c_str());
          return false;
        }
        a.domains.push_back(found);
      }
    } else {
      std::fprintf(stderr, "unknown flag %s\n%s", k.c_str(), kUsage);
      return false;
    }
  }
  if (a.domains.empty())
    for (const PaperDomain& d : kPaperDomains) a.domains.push_back(&d);
  return true;
}

struct BenchBackend {
  std::string name, device;
  std::unique_ptr<Backend> backend;
};

struct Timing {
  int min_runs, max_runs;
  double min_seconds;
};

struct Outcome {
  RefineReport report;
  Mesh mesh;
  double median_ms = 0, min_ms = 0;  // wall time
  double median_cpu_ms = 0;          // CPU time of the whole process (the host MIS sorts big sets on threads)
  int runs = 0;
};

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Refines copies of the same initial mesh on one backend until the timing policy is met; keeps the first mesh.
Outcome refine_timed(Backend& backend, const Mesh& initial, const RefineOptions& opt, const Timing& timing) {
  Outcome out;
  std::vector<double> ms, cpu_ms;
  double spent = 0;
  while ((out.runs < timing.min_runs || spent < timing.min_seconds) && out.runs < timing.max_runs) {
    Mesh m = initial;
    const auto t = Clock::now();
    const double cpu0 = process_cpu_seconds();
    Refiner r(backend, m, opt);
    out.report = r.run();
    const double s = seconds_since(t);
    cpu_ms.push_back(1e3 * (process_cpu_seconds() - cpu0));
    ms.push_back(1e3 * s);
    spent += s;
    ++out.runs;
    if (out.runs == 1) out.mesh = std::move(m);
  }
  out.median_ms = median(ms);
  out.median_cpu_ms = median(cpu_ms);
  out.min_ms = *std::min_element(ms.begin(), ms.end());
  return out;
}

std::vector<BenchBackend> open_backends(const std::vector<std::string>& names) {
  std::vector<BenchBackend> out;
  for (const std::string& n : names) {
    BackendRequest req;
    req.name = n;
    std::string why_not;
    std::unique_ptr<Backend> b = make_backend(req, why_not);
    if (!b) {
      std::fprintf(stderr, "note: backend %s skipped: %s\n", n.c_str(), why_not.c_str());
      continue;
    }
    out.push_back({n, backend_device(*b), std::move(b)});
    std::fprintf(stderr, "backend %s: %s\n", n.c_str(), out.back().device.c_str());
  }
  return out;
}

constexpr const char* kCsvHeader =
    "domain,file,stop,shells,initial_triangles,initial_mean_quality,triangulate_ms,final_triangles,"
    "final_mean_quality,min_angle,stop_reason,iterations,steiner,refine_ms_median,runs,check,"
    "paper_initial_triangles,paper_initial_quality,paper_final_triangles,paper_serial_ms,machine,"
    "backend,device,max_area,refine_ms_min,identical_to,paper_gpu_ms,refine_cpu_ms_median";

struct Row {
  const PaperDomain* domain = nullptr;
  PaperStop stop = PaperStop::kPaper;
  bool shells = false;
  double max_area = -1;  // <= 0: none
  const BenchBackend* backend = nullptr;
  std::string label;  // the backend's name, "/device-mis" appended in that mode
  uint32_t initial_triangles = 0;
  double initial_quality = 0, triangulate_ms = 0;
  const Outcome* outcome = nullptr;
  QualityStats final_quality;
  std::string check;
  std::string identical_to = "-";  // the backend whose mesh this one equals; "no" when it differs
};

void print_markdown_header() {
  std::printf(
      "| domain | stop | shells | -a | backend | device | initial triangles | initial mean quality | final triangles | "
      "final mean quality | min angle | stop reason | iterations | refine ms (median) | CPU ms | runs | check | "
      "paper final | "
      "paper serial ms | paper GPU ms |\n"
      "|---|---|---|---:|---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---|---:|---:|---:|\n");
}

void print_row(const Row& r, const std::string& csv) {
  const PaperDomain& d = *r.domain;
  const Outcome& o = *r.outcome;
  const int paper_final = r.shells ? d.paper_final_on : d.paper_final_off;
  const double paper_ms = r.shells ? d.paper_ms_on : d.paper_ms_off;
  const double paper_gpu_ms = r.shells ? d.paper_gpu_ms_on : d.paper_gpu_ms_off;
  const std::string area = r.max_area > 0 ? sci(r.max_area) : "-";
  std::printf("| %s | %s | %s | %s | %s | %s | %u | %.4f | %u | %.4f | %.2f | %s | %u | %.3f | %.3f | %d | %s | %d | %g | "
              "%g |\n",
              d.name, stop_name(r.stop), r.shells ? "on" : "off", area.c_str(), r.label.c_str(),
              r.backend->device.c_str(), r.initial_triangles, r.initial_quality, o.mesh.num_triangles(),
              r.final_quality.mean_quality, r.final_quality.min_angle_deg, to_string(o.report.stop),
              o.report.iterations, o.median_ms, o.median_cpu_ms, o.runs, r.check.c_str(), paper_final, paper_ms,
              paper_gpu_ms);
  std::fflush(stdout);
  if (csv.empty()) return;
  append_csv(csv, kCsvHeader,
             csv_field(d.name) + "," + d.file + "," + stop_name(r.stop) + "," + (r.shells ? "1" : "0") + "," +
                 std::to_string(r.initial_triangles) + "," + sci(r.initial_quality) + "," + sci(r.triangulate_ms) +
                 "," + std::to_string(o.mesh.num_triangles()) + "," + sci(r.final_quality.mean_quality) + "," +
                 sci(r.final_quality.min_angle_deg) + "," + to_string(o.report.stop) + "," +
                 std::to_string(o.report.iterations) + "," + std::to_string(o.report.steiner_points) + "," +
                 sci(o.median_ms) + "," + std::to_string(o.runs) + "," + csv_field(r.check) + "," +
                 std::to_string(d.paper_initial_triangles) + "," + sci(d.paper_initial_quality) + "," +
                 std::to_string(paper_final) + "," + sci(paper_ms) + "," + csv_field(machine_name()) + "," +
                 r.label + "," + csv_field(r.backend->device) + "," + (r.max_area > 0 ? sci(r.max_area) : "") +
                 "," + sci(o.min_ms) + "," + r.identical_to + "," + sci(paper_gpu_ms) + "," + sci(o.median_cpu_ms));
}

// Checker (not timed): topology, Delaunay, conformity, total area, the area bound; the angle bound only when
// refinement converged (a mean-quality stop leaves poor triangles by design).
std::string check(const Mesh& m, const Pslg& pslg, double domain_area, const RefineOptions& opt,
                  const RefineReport& rep, const std::string& what) {
  CheckOptions co;
  co.expected_area = domain_area;
  co.pslg = &pslg;
  co.max_area = opt.max_area;
  if (rep.stop == StopReason::kConverged) co.min_angle_deg = opt.min_angle_deg;
  const CheckReport cr = check_mesh(m, co);
  if (cr.ok) return "ok";
  std::fprintf(stderr, "%s: checker: %s\n", what.c_str(), cr.summary().c_str());
  return "FAILED";
}

// One untimed run per GPU backend and independent-set mode, so lazy module loading and first allocations land in
// no row.
void warm_up(std::vector<BenchBackend>& backends, const std::vector<bool>& mis_modes, const Mesh& initial) {
  for (BenchBackend& b : backends) {
    if (b.name == "cpu") continue;
    for (bool device_mis : mis_modes) {
      Mesh m = initial;
      RefineOptions opt = paper_options(PaperStop::kQ30, true, -1);
      opt.device_mis = device_mis;
      Refiner r(*b.backend, m, opt);
      r.run();
    }
  }
}

struct DomainInput {
  Pslg pslg;
  InitialTriangulation init;
  QualityStats initial_quality;
  double triangulate_ms = 0;
};

DomainInput prepare(const std::string& assets, const PaperDomain& d) {
  DomainInput in;
  in.pslg = read_pslg(assets + "/" + d.file + ".poly");
  std::vector<std::string> warnings;
  validate_pslg(in.pslg, warnings);
  const auto t = Clock::now();
  in.init = triangulate(in.pslg, {});
  in.triangulate_ms = 1e3 * seconds_since(t);
  in.initial_quality = quality_stats(in.init.mesh);
  return in;
}

struct Config {
  const PaperDomain* domain;
  PaperStop stop;
  bool shells;
  bool device_mis;
  double max_area;  // <= 0: none
  Timing timing;
};

// One configuration on every backend: the first backend's mesh is checked, the others are compared with it.
// Returns the number of rows that failed (a backend error, or a mesh the checker rejected).
int run_config(const Args& a, std::vector<BenchBackend>& backends, const DomainInput& in, const Config& c) {
  const PaperDomain& d = *c.domain;
  RefineOptions opt = paper_options(c.stop, c.shells, c.max_area);
  opt.device_mis = c.device_mis;
  const std::string what = std::string(d.file) + " " + stop_name(c.stop) + " shells " + (c.shells ? "on" : "off");
  std::unique_ptr<Outcome> reference;
  std::string reference_name, reference_check;
  int failures = 0;
  for (BenchBackend& b : backends) {
    const std::string label = b.name + (c.device_mis ? "/device-mis" : "");
    auto o = std::make_unique<Outcome>();
    try {
      *o = refine_timed(*b.backend, in.init.mesh, opt, c.timing);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s on %s: %s\n", what.c_str(), label.c_str(), e.what());
      ++failures;
      continue;
    }
    Row row;
    row.domain = &d;
    row.stop = c.stop;
    row.shells = c.shells;
    row.max_area = c.max_area;
    row.backend = &b;
    row.label = label;
    row.initial_triangles = in.init.mesh.num_triangles();
    row.initial_quality = in.initial_quality.mean_quality;
    row.triangulate_ms = in.triangulate_ms;
    row.outcome = o.get();
    row.final_quality = quality_stats(o->mesh);
    if (reference && same_mesh(reference->mesh, o->mesh)) {
      row.identical_to = reference_name;
      row.check = reference_check;  // the same mesh gets the same verdict
    } else {
      if (reference) row.identical_to = "no";
      row.check = check(o->mesh, in.pslg, in.init.domain_area, opt, o->report, what + " on " + label);
    }
    if (row.check != "ok") ++failures;
    print_row(row, a.csv);
    // One picture per configuration (the million-triangle meshes would only be a colour field at 900 pixels).
    if (!a.png_dir.empty() && c.stop != PaperStop::kQ30Million && !c.device_mis && !reference) {
      SvgOptions so;
      so.width_px = 900;
      write_png(a.png_dir + "/" + d.file + "_" + stop_name(c.stop) + (c.shells ? "_shells" : "_noshells") + ".png",
                o->mesh, so);
    }
    if (!reference) reference = std::move(o), reference_name = label, reference_check = row.check;
  }
  return failures;
}

int main_impl(int argc, char** argv) {
  Args a;
  if (!parse_args(argc, argv, a)) return 2;
  std::vector<BenchBackend> backends = open_backends(a.backends);
  if (backends.empty()) {
    std::fprintf(stderr, "bench_paper_table: none of the backends asked for can run here\n");
    return 1;
  }
  if (!a.png_dir.empty()) std::filesystem::create_directories(a.png_dir);  // a device run's fresh $OUT/...
  print_markdown_header();
  int failures = 0;
  for (size_t k = 0; k < a.domains.size(); ++k) {
    const PaperDomain& d = *a.domains[k];
    const DomainInput in = prepare(a.assets, d);
    if (k == 0) warm_up(backends, a.mis_modes, in.init.mesh);
    for (PaperStop stop : a.stops) {
      const bool million = stop == PaperStop::kQ30Million;
      const double max_area = million ? area_bound_for(in.init.domain_area, a.target_triangles) : -1;
      const Timing timing = million ? Timing{1, a.max_runs_1m, a.min_seconds_1m} : Timing{3, 200, a.min_seconds};
      for (bool shells : {false, true})
        for (bool device_mis : a.mis_modes)
          failures += run_config(a, backends, in, Config{&d, stop, shells, device_mis, max_area, timing});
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
