#include "progress.h"

#include <cmath>
#include <cstdio>
#include <numbers>

namespace gdmr {

Progress::Progress(std::ostream& err, bool enabled, bool every_iteration, double min_interval_s)
    : err_(err), enabled_(enabled), every_(every_iteration), interval_(min_interval_s) {
  start_ = last_ = Clock::now();
}

bool Progress::operator()(const IterationStats& it) {
  if (!enabled_) return true;
  const auto now = Clock::now();
  if (!every_ && std::chrono::duration<double>(now - last_).count() < interval_) return true;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  char buf[256];
  if (it.segment_phase) {
    std::snprintf(buf, sizeof buf, "gdmr: iteration %u: %llu triangles, split %llu encroached subsegments, %s",
                  it.iteration, static_cast<unsigned long long>(it.triangles),
                  static_cast<unsigned long long>(it.winners), format_seconds(elapsed).c_str());
  } else {
    std::snprintf(buf, sizeof buf, "gdmr: iteration %u: %llu triangles, %llu poor, worst angle %.2f deg, %s",
                  it.iteration, static_cast<unsigned long long>(it.triangles),
                  static_cast<unsigned long long>(it.poor), angle_from_radius_edge(it.worst_ratio),
                  format_seconds(elapsed).c_str());
  }
  err_ << buf << '\n' << std::flush;
  ++lines_;
  return true;
}

double angle_from_radius_edge(double ratio) {
  if (!(ratio > 0)) return 60;          // nothing measured (no non-exempt triangle): nothing is poor
  if (!std::isfinite(ratio)) return 0;  // a degenerate triangle
  const double s = 1.0 / (2.0 * ratio);
  return s >= 1 ? 90 : std::asin(s) * 180.0 / std::numbers::pi;
}

std::string format_seconds(double s) {
  char buf[64];
  if (s < 1)
    std::snprintf(buf, sizeof buf, "%.1f ms", s * 1e3);
  else if (s < 10)
    std::snprintf(buf, sizeof buf, "%.2f s", s);
  else if (s < 120)
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  else
    std::snprintf(buf, sizeof buf, "%d min %d s", static_cast<int>(s / 60), static_cast<int>(std::fmod(s, 60)));
  return buf;
}

}  // namespace gdmr
