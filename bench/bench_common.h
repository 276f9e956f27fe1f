// Small helpers shared by the benchmark programs: a wall clock, the machine's name for result files, and CSV
// appending (one header per file, written only when the file is new, so several runs can share a file).
#pragma once
#include <algorithm>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace gdmr::bench {

template <class A>
bool same_array(const A& a, const A& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

// The same mesh, bit for bit: coordinates, vertex kinds, triangles, their neighbours and subsegment marks.
inline bool same_mesh(const Mesh& a, const Mesh& b) {
  return same_array(a.points, b.points) && same_array(a.vert_kind, b.vert_kind) && same_array(a.tri_v, b.tri_v) &&
         same_array(a.tri_n, b.tri_n) && same_array(a.tri_seg, b.tri_seg);
}

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU time of the calling thread. Every benchmark here is single-threaded, so on a shared machine (other builds
// running) this is the figure that does not depend on how often the scheduler ran someone else; wall time is
// reported beside it.
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// Wall and thread-CPU time since construction.
struct Stopwatch {
  Clock::time_point wall0 = Clock::now();
  double cpu0 = thread_cpu_seconds();
  double wall() const { return seconds_since(wall0); }
  double cpu() const { return thread_cpu_seconds() - cpu0; }
};

// The 1-minute load average, recorded with each result so a noisy run can be recognised afterwards.
inline double load_average() {
  std::ifstream in("/proc/loadavg");
  double l = -1;
  in >> l;
  return l;
}

// "<cores>-core <CPU model>" from /proc/cpuinfo, so every CSV row says where it was measured.
inline std::string machine_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  int cores = 0;
  while (std::getline(in, line)) {
    if (line.rfind("processor", 0) == 0) ++cores;
    if (line.rfind("model name", 0) == 0 && model == "unknown CPU") {
      const size_t c = line.find(':');
      if (c != std::string::npos) model = line.substr(line.find_first_not_of(' ', c + 1));
    }
  }
  return std::to_string(cores) + "-core " + model;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Appends one row; writes `header` first when the file does not exist yet or is empty.
inline void append_csv(const std::string& path, const std::string& header, const std::string& row) {
  bool fresh = true;
  {
    std::ifstream probe(path, std::ios::ate);
    fresh = !probe || probe.tellg() == 0;
  }
  std::ofstream out(path, std::ios::app);
  if (!out) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return;
  }
  if (fresh) out << header << "\n";
  out << row << "\n";
}

// A CSV field, quoted (and inner quotes doubled) when it holds a comma, quote or newline.
inline std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

// Fixed-precision number for CSV and markdown cells.
inline std::string num(double x, int digits = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}
inline std::string sci(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace gdmr::bench
