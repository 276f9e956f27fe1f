// Backends side by side on one input and several area bounds, in one run on one machine: the serial reference,
// each GPU backend that is built and has a device, and CGAL's mesher, end to end (input read to mesh in host
// memory), with the per-pass GPU profile. Writes a markdown table to stdout and appends CSV rows.
//
//   bench_backends INPUT ANGLE AREA [AREA ...] [--backends cpu,vulkan,cuda] [--mis host,device,device-passes]
//                  [--batch N] [--cpu-max-triangles N] [--cgal-max-triangles N] [--no-check] [--check-distinct]
//                  [--csv FILE] [--mis-sizes FILE]
// --mis: the independent-set modes to run each backend with, a comma list of
//     host           the host's greedy MIS (the paper's method; rows "vulkan")
//     device         device-side MIS in the GPU-resident loop (RefineOptions::resident; rows "vulkan/device-mis")
//     device-passes  device-side MIS, the host driving each pass (resident = false; rows "vulkan/device-passes")
//   The serial reference has no resident loop and runs the same rule pass by pass in both device modes (the same
//   mesh), so it runs device-passes only when device is not also asked for.
// --batch: iterations per submit of the resident loop (RefineOptions::resident_batch).
// --cpu-max-triangles / --cgal-max-triangles: skip the serial reference / CGAL's mesher where the mesh is expected to
//   be larger (0: never run it). The expectation is the triangle count of a row already run at this area, else
//   1.6 x domain area / area (-q30 meshes of Lake Superior and the square with holes have 1.54 and 1.58 x that).
// --check-distinct: at each area, the first mesh of each MIS rule (host; device and device-passes share one) goes
//   through the exact checker and is kept; a later mesh of that rule that is bit-identical to it (the expected
//   outcome: the tests assert it) gets its verdict instead of a second check ("identical to <backend>, check ok"),
//   one that differs is checked too. Halves the checking at 100M triangles, where one check takes about a minute.
// --mis-sizes: per iteration, the device-side MIS's set size next to the host greedy MIS's on the same candidates
// (an untimed serial run with RefineOptions::compare_mis per area; the device sets are the same on every backend).
//
// "vs cpu" divides the serial reference's time by the row's, for the same MIS rule (the serial device-MIS run makes the
// device rows' mesh), else (marked *) the serial host-MIS run.
// Every row reports triangles per second (end to end), the device memory the GPU backend held at the end of the run
// in bytes per triangle, the time of the exact checker (not counted in the end-to-end time) and the process's peak
// resident host memory so far.
#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.h"
#include "cgal_mesher.h"
#include "check/checker.h"
#include "check/quality_stats.h"
#include "core/mesh.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"
#include "refine/driver.h"
#include "triangulate/initial_triangulation.h"
#ifdef GDMR_HAVE_VULKAN
#include "backends/vulkan/vk_backend.h"
#include "backends/vulkan/vk_context.h"
#endif
#ifdef GDMR_HAVE_CUDA
#include "backends/cuda/cuda_backend.h"
#endif

using namespace gdmr;
using namespace gdmr::bench;

namespace {

// The independent-set modes of --mis.
enum class Mis { kHost, kDevice, kDevicePasses };
const char* mis_name(Mis m) { return m == Mis::kHost ? "host" : m == Mis::kDevice ? "device" : "device-passes"; }
const char* mis_suffix(Mis m) { return m == Mis::kHost ? "" : m == Mis::kDevice ? "/device-mis" : "/device-passes"; }

struct Row {
  std::string backend, device, status, mis = "host";
  double area = 0, seconds = 0, setup = 0, min_angle = 0, check_seconds = 0;
  double classify = 0, select = 0, insert = 0, flip = 0, resident = 0;  // resident: the resident loop's wall time
  uint64_t submits = 0;  // the resident loop's submits (host round trips)
  uint64_t triangles = 0, iterations = 0, device_bytes = 0, peak_rss = 0;
  uint64_t peak_device_bytes = 0;  // the most device memory the GPU backend held at once (transient copies included)
  double fetch = 0;                // the GPU backend's fetch of the mesh into host memory (s), in `seconds`
  uint32_t batch = 0;  // resident_batch of a device-mis row, else 0
  std::string profile;
  double tri_per_s() const { return seconds > 0 ? triangles / seconds : 0; }
  double bytes_per_triangle() const { return triangles ? static_cast<double>(device_bytes) / triangles : 0; }
  double peak_bytes_per_triangle() const { return triangles ? static_cast<double>(peak_device_bytes) / triangles : 0; }
};

// The process's peak resident set so far, in bytes (host memory: meshes, the checker, the backends' host copies).
uint64_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<uint64_t>(u.ru_maxrss) * 1024;
}

// --check-distinct: the first checked mesh of one MIS rule at the current area, with its verdict.
struct CheckedMesh {
  std::string backend, verdict;  // verdict: ", check ok" or ", CHECK FAILED: ..."
  double min_angle = 0;
  Mesh mesh;
};

std::unique_ptr<Backend> make(const std::string& name, std::string& device) {
  if (name == "cpu") {
    device = "1 CPU core";
    return make_cpu_backend();
  }
#ifdef GDMR_HAVE_VULKAN
  if (name == "vulkan") {
    VulkanBackendOptions o;
    o.profile = true;
    auto b = make_vulkan_backend(o);
    device = b->context().device_name();
    return b;
  }
#endif
#ifdef GDMR_HAVE_CUDA
  if (name == "cuda") {
    CudaBackendOptions o;
    o.profile = true;
    auto b = make_cuda_backend_api(o);
    device = b->device_name();
    return b;
  }
#endif
  throw std::runtime_error("backend " + name + " is not built");
}

// "name 1.2 ms (34); ..." for either GPU backend's profile records (both have name, ms and dispatches).
// The profile record of the fetch (host arrays + download), in seconds.
template <class Records>
double fetch_seconds(const Records& records) {
  for (const auto& p : records)
    if (p.name.rfind("host: fetch", 0) == 0) return p.ms / 1000;
  return 0;
}

template <class Records>
void append_profile(std::ostringstream& s, const Records& records) {
  for (const auto& p : records) {
    char line[128];
    std::snprintf(line, sizeof line, "%s %.1f ms (%llu); ", p.name.c_str(), p.ms, (unsigned long long)p.dispatches);
    s << line;
  }
}

std::string profile_of(Backend& b) {
  std::ostringstream s;
#ifdef GDMR_HAVE_VULKAN
  if (auto* v = dynamic_cast<VulkanBackendApi*>(&b)) append_profile(s, v->profile());
#endif
#ifdef GDMR_HAVE_CUDA
  if (auto* c = dynamic_cast<CudaBackendApi*>(&b)) append_profile(s, c->profile());
#endif
  return s.str();
}

// checked: with --check-distinct, the kept mesh of this row's MIS rule at this area (empty backend: none yet).
Row run_gdmr(const std::string& name, const std::string& input, double angle, double area, bool check, Mis mis,
             uint32_t batch, CheckedMesh* checked) {
  Row row;
  row.backend = name + mis_suffix(mis);
  row.mis = mis_name(mis);
  row.area = area;
  Stopwatch setup;
  std::unique_ptr<Backend> backend = make(name, row.device);  // device and pipelines: once per process, not per mesh
  row.setup = setup.wall();
  Stopwatch sw;
  Pslg p = read_pslg(input);
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = angle;
  opt.max_area = area;
  opt.device_mis = mis != Mis::kHost;
  opt.resident = mis == Mis::kDevice;
  if (batch > 0) opt.resident_batch = batch;
  if (mis == Mis::kDevice && name != "cpu") row.batch = opt.resident_batch;  // the serial reference has no batches
  bool bounds_met = false;
  {
    Refiner r(*backend, init.mesh, opt);
    const RefineReport& rep = r.run();  // ends with the mesh fetched into host memory
    row.seconds = sw.wall();
    row.iterations = rep.iterations;
    row.classify = rep.seconds_classify;
    row.select = rep.seconds_select;
    row.insert = rep.seconds_insert;
    row.flip = rep.seconds_flip;
    row.resident = rep.seconds_resident;
    row.submits = rep.resident_submits;
    row.status = to_string(rep.stop);
    bounds_met = meets_bounds(rep);
    row.profile = profile_of(*backend);
#ifdef GDMR_HAVE_VULKAN
    if (auto* v = dynamic_cast<VulkanBackendApi*>(backend.get())) {
      row.device_bytes = v->device_bytes();
      row.peak_device_bytes = v->peak_device_bytes();
      row.fetch = fetch_seconds(v->profile());
    }
#endif
#ifdef GDMR_HAVE_CUDA
    if (auto* c = dynamic_cast<CudaBackendApi*>(backend.get())) {
      row.device_bytes = c->device_bytes();
      row.peak_device_bytes = c->peak_device_bytes();
      row.fetch = fetch_seconds(c->profile());
    }
#endif
  }  // the Refiner is done with init.mesh (which --check-distinct may keep)
  backend.reset();  // device memory and the backend's host staging go before the check
  row.triangles = init.mesh.num_triangles();
  if (check && checked && !checked->backend.empty() && same_mesh(checked->mesh, init.mesh)) {
    row.status += ", identical to " + checked->backend + checked->verdict;  // the same mesh, the same verdict
    row.min_angle = checked->min_angle;
  } else if (check) {
    if (checked && !checked->backend.empty()) row.status += ", differs from " + checked->backend + "'s mesh";
    CheckOptions c;
    c.pslg = &p;
    if (bounds_met) {  // a run stopped early (a resource limit, a cap) promises no bounds: the rest is checked
      c.min_angle_deg = angle;
      c.max_area = area;
    }
    c.expected_area = init.domain_area;
    Stopwatch cw;
    const CheckReport cr = check_mesh(init.mesh, c);
    row.check_seconds = cw.wall();
    const std::string verdict = cr.ok ? ", check ok" : ", CHECK FAILED: " + cr.summary().substr(0, 200);
    row.status += verdict;
    row.min_angle = cr.min_angle_deg;  // the same measure as quality_stats' (a second pass costs ~30 s at 100M)
    if (checked && checked->backend.empty()) {
      checked->backend = row.backend;
      checked->verdict = verdict;
      checked->min_angle = row.min_angle;
      checked->mesh = std::move(init.mesh);
    }
  } else {
    row.min_angle = quality_stats(init.mesh).min_angle_deg;
  }
  row.peak_rss = peak_rss_bytes();
  return row;
}

// Area of the meshed domain (read, validate, initial triangulation: milliseconds), for --cpu/--cgal-max-triangles.
double domain_area_of(const std::string& input) {
  Pslg p = read_pslg(input);
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  return triangulate(p, {}).domain_area;
}

// Per iteration of a device-MIS run: candidates, the device set and the host greedy set on the same candidates.
void write_mis_sizes(const std::string& path, const std::string& input, double angle, double area) {
  Pslg p = read_pslg(input);
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  InitialTriangulation init = triangulate(p, {});
  RefineOptions opt;
  opt.quality = true;
  opt.min_angle_deg = angle;
  opt.max_area = area;
  opt.device_mis = true;
  opt.compare_mis = true;
  auto backend = make_cpu_backend();
  Refiner r(*backend, init.mesh, opt);
  const RefineReport& rep = r.run();
  uint64_t dev = 0, host = 0;
  for (const IterationStats& it : rep.per_iteration) {
    std::ostringstream line;
    line << csv_field(input) << ',' << angle << ',' << area << ',' << it.iteration << ',' << (it.segment_phase ? "segments" : "triangles")
         << ',' << it.candidates << ',' << it.winners << ',' << it.host_mis_winners;
    append_csv(path, "input,angle,area,iteration,phase,candidates,device_mis_winners,host_mis_winners", line.str());
    dev += it.winners;
    host += it.host_mis_winners;
  }
  std::printf("- device-MIS sets, -a%g: %llu winners over %u iterations against %llu for the host greedy MIS on the same "
              "candidates (%.1f%%)\n", area, (unsigned long long)dev, rep.iterations, (unsigned long long)host,
              host ? 100.0 * dev / host : 0.0);
}

Row run_cgal(const std::string& input, double angle, double area) {
  Row row;
  row.backend = "cgal";
  row.device = "1 CPU core";
  row.area = area;
  Stopwatch sw;
  Pslg p = read_pslg(input);
  std::vector<std::string> warnings;
  validate_pslg(p, warnings);
  CgalMeshOptions o;
  o.min_angle_deg = angle;
  o.max_edge = equilateral_edge(area);
  CgalMeshResult res = cgal_mesh(p, o);
  row.seconds = sw.wall();
  row.triangles = res.triangles;
  row.status = res.status + " (size bound on edge length: see docs/BENCHMARKS.md)";
  row.min_angle = quality_stats(res.mesh).min_angle_deg;
  row.mis = "-";
  row.peak_rss = peak_rss_bytes();
  return row;
}

// One CSV row per run, appended as soon as the run ends (a step killed by `timeout` keeps the rows before it). New
// columns go at the end, so readers of older files keep working.
void append_row(const std::string& csv, const std::string& input, double angle, const Row& r) {
  static const std::string machine = machine_name();
  const std::string header =
      "machine,input,angle,area,backend,device,triangles,iterations,seconds,classify,select,insert,flip,min_angle,status,"
      "mis,batch,setup,tri_per_s,device_bytes,device_bytes_per_triangle,check_seconds,peak_rss_bytes,resident,"
      "resident_submits,peak_device_bytes,peak_device_bytes_per_triangle,fetch_seconds";
  std::ostringstream line;
  line << csv_field(machine) << ',' << csv_field(input) << ',' << angle << ',' << r.area << ',' << r.backend << ','
       << csv_field(r.device) << ',' << r.triangles << ',' << r.iterations << ',' << r.seconds << ',' << r.classify << ','
       << r.select << ',' << r.insert << ',' << r.flip << ',' << r.min_angle << ',' << csv_field(r.status) << ','
       << r.mis << ',' << r.batch << ',' << r.setup << ',' << sci(r.tri_per_s()) << ',' << r.device_bytes << ','
       << num(r.bytes_per_triangle(), 2) << ',' << r.check_seconds << ',' << r.peak_rss << ',' << r.resident << ','
       << r.submits << ',' << r.peak_device_bytes << ',' << num(r.peak_bytes_per_triangle(), 2) << ',' << r.fetch;
  append_csv(csv, header, line.str());
  std::fprintf(stderr, "[bench_backends] %s -a%g: %llu triangles, %.3f s end to end, check %.2f s, %s\n",
               r.backend.c_str(), r.area, (unsigned long long)r.triangles, r.seconds, r.check_seconds, r.status.c_str());
}

std::vector<std::string> split_commas(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string n; std::getline(ss, n, ',');)
    if (!n.empty()) out.push_back(n);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> pos;
  std::string backends = "cpu,vulkan,cuda", csv = "bench/results/backends.csv", mis = "host", mis_sizes;
  uint64_t cgal_max = 5'000'000, cpu_max = UINT64_MAX;
  uint32_t batch = 0;  // 0: RefineOptions' default
  bool check = true, check_distinct = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--backends" && i + 1 < argc) backends = argv[++i];
    else if (a == "--cgal-max-triangles" && i + 1 < argc) cgal_max = std::stoull(argv[++i]);
    else if (a == "--cpu-max-triangles" && i + 1 < argc) cpu_max = std::stoull(argv[++i]);
    else if (a == "--batch" && i + 1 < argc) {
      batch = static_cast<uint32_t>(std::stoul(argv[++i]));
      if (batch == 0) {
        std::fprintf(stderr, "--batch: at least 1 iteration per submit\n");
        return 2;
      }
    }
    else if (a == "--no-check") check = false;
    else if (a == "--check-distinct") check_distinct = true;
    else if (a == "--csv" && i + 1 < argc) csv = argv[++i];
    else if (a == "--mis" && i + 1 < argc) mis = argv[++i];
    else if (a == "--mis-sizes" && i + 1 < argc) mis_sizes = argv[++i];
    else pos.push_back(a);
  }
  std::vector<Mis> modes;
  for (const std::string& m : split_commas(mis)) {
    if (m == "host") modes.push_back(Mis::kHost);
    else if (m == "device") modes.push_back(Mis::kDevice);
    else if (m == "device-passes") modes.push_back(Mis::kDevicePasses);
    else {
      std::fprintf(stderr, "--mis: '%s' is not host, device or device-passes\n", m.c_str());
      return 2;
    }
  }
  if (pos.size() < 3) {
    std::fprintf(stderr, "usage: bench_backends INPUT ANGLE AREA [AREA ...] [--backends cpu,vulkan,cuda] "
                         "[--mis host,device,device-passes] [--batch N] [--cpu-max-triangles N] "
                         "[--cgal-max-triangles N] [--no-check] [--check-distinct] [--csv FILE] [--mis-sizes FILE]\n");
    return 2;
  }
  const std::string input = pos[0];
  const double angle = std::stod(pos[1]);
  const std::vector<std::string> names = split_commas(backends);
  const double domain_area = (cpu_max != UINT64_MAX || cgal_max > 0) ? domain_area_of(input) : 0;

  std::printf("| input | -q | -a | backend | device | triangles | iterations | end to end (s) | Mtri/s | vs cpu | min angle "
              "| device MiB | device B/tri | peak B/tri | fetch (s) | check (s) | status |\n");
  std::printf("| --- | ---: | ---: | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n");
  std::vector<Row> all;
  std::vector<std::string> notes;  // printed under the table
  bool starred = false;
  for (size_t k = 2; k < pos.size(); ++k) {
    const double area = std::stod(pos[k]);
    std::vector<Row> rows;
    CheckedMesh checked[2];  // --check-distinct: per MIS rule (host, device), freed at the next area
    // The mesh size this area gives: a row already run here, else the domain-area estimate.
    auto expected = [&]() -> uint64_t {
      if (!rows.empty()) return rows.front().triangles;
      return area > 0 ? static_cast<uint64_t>(1.6 * domain_area / area) : 0;
    };
    for (const std::string& n : names) {
      if (n == "cpu" && cpu_max != UINT64_MAX && expected() > cpu_max) {
        char note[160];
        std::snprintf(note, sizeof note, "- cpu skipped at -a%g: about %llu triangles expected, above --cpu-max-triangles %llu",
                      area, (unsigned long long)expected(), (unsigned long long)cpu_max);
        notes.push_back(note);
        continue;
      }
      bool ran_device = false;
      for (const Mis m : modes) {
        // The serial reference has no resident loop: its device-passes run would repeat its device run.
        if (n == "cpu" && m == Mis::kDevicePasses && ran_device) continue;
        if (m == Mis::kDevice) ran_device = true;
        try {
          CheckedMesh* c = check_distinct ? &checked[m == Mis::kHost ? 0 : 1] : nullptr;
          rows.push_back(run_gdmr(n, input, angle, area, check, m, batch, c));
          append_row(csv, input, angle, rows.back());
        } catch (const std::exception& e) {
          std::fprintf(stderr, "%s (%s): %s (skipped)\n", n.c_str(), mis_name(m), e.what());
        }
      }
    }
    // CGAL only where it finishes in reasonable time (it is ~5x slower than the serial reference).
    if (cgal_max > 0 && expected() <= cgal_max) {  // 0: never
      rows.push_back(run_cgal(input, angle, area));
      append_row(csv, input, angle, rows.back());
    }
    // vs cpu: against the serial reference's row of the same MIS rule (the same mesh), else its host-MIS row (*).
    double cpu_host = 0, cpu_device = 0;
    for (const Row& r : rows) {
      if (r.backend == "cpu") cpu_host = r.seconds;
      if (r.backend == "cpu/device-mis" || r.backend == "cpu/device-passes") cpu_device = r.seconds;
    }
    for (const Row& r : rows) {
      const bool gpu = r.device_bytes > 0;
      const bool device_rule = r.mis == "device" || r.mis == "device-passes";
      const double same = device_rule ? cpu_device : cpu_host, cpu_s = same > 0 ? same : cpu_host;
      std::string vs = "-";
      if (cpu_s > 0) {
        vs = num(cpu_s / r.seconds, cpu_s / r.seconds < 10 ? 2 : 1) + "x";
        if (same == 0) {
          vs += "*";
          starred = true;
        }
      }
      std::printf("| %s | %g | %g | %s | %s | %llu | %llu | %.3f | %.2f | %s | %.2f | %s | %s | %s | %s | %s | %s |\n", input.c_str(),
                  angle, area, r.backend.c_str(), r.device.c_str(), (unsigned long long)r.triangles,
                  (unsigned long long)r.iterations, r.seconds, r.tri_per_s() / 1e6,
                  vs.c_str(), r.min_angle,
                  gpu ? num(r.device_bytes / 1048576.0, 1).c_str() : "-", gpu ? num(r.bytes_per_triangle(), 1).c_str() : "-",
                  gpu ? num(r.peak_bytes_per_triangle(), 1).c_str() : "-", gpu ? num(r.fetch, 3).c_str() : "-",
                  r.backend == "cgal" || !check ? "-" : num(r.check_seconds, 2).c_str(), r.status.c_str());
      std::fflush(stdout);
      all.push_back(r);
    }
  }
  if (starred) notes.push_back("- vs cpu: the serial reference's time for the same MIS rule (the same mesh); * its host-MIS time");
  if (!notes.empty()) std::printf("\n");
  for (const std::string& n : notes) std::printf("%s\n", n.c_str());
  if (!mis_sizes.empty()) {
    std::printf("\nIndependent-set sizes (untimed serial runs, --mis-sizes %s):\n", mis_sizes.c_str());
    for (size_t k = 2; k < pos.size(); ++k) write_mis_sizes(mis_sizes, input, angle, std::stod(pos[k]));
  }
  std::printf("\nPhases (driver wall time, s) and GPU profile:\n");
  for (const Row& r : all) {
    if (r.backend == "cgal") continue;
    std::printf("- %s -a%g: classify %.3f, select %.3f, insert %.3f, flip %.3f, resident loop %.3f (%llu submits); "
                "setup %.2f s; device memory %.1f MiB (%.1f B/triangle, peak %.1f); fetch %.3f s; check %.2f s; host peak RSS %.0f MiB; %s\n",
                r.backend.c_str(), r.area, r.classify, r.select, r.insert, r.flip, r.resident,
                (unsigned long long)r.submits, r.setup, r.device_bytes / 1048576.0, r.bytes_per_triangle(),
                r.peak_bytes_per_triangle(), r.fetch,
                r.check_seconds, r.peak_rss / 1048576.0, r.profile.c_str());
  }
  return 0;
}
