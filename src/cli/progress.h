// Progress lines on stderr while refinement runs: at most a few per second, so a run of millions of triangles
// shows it is alive without flooding a terminal or a CI log, and a run shorter than the interval prints none.
#pragma once
#include <chrono>
#include <ostream>
#include <string>

#include "api/pipeline.h"  // IterationStats

namespace gdmr {

class Progress {
 public:
  // enabled = false (-Q) prints nothing; every_iteration (-VV) prints every iteration, unthrottled.
  Progress(std::ostream& err, bool enabled, bool every_iteration, double min_interval_s = 0.4);
  // The Refiner observer. Never asks to abort.
  bool operator()(const IterationStats& it);
  int lines_printed() const { return lines_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::ostream& err_;
  bool enabled_, every_;
  double interval_;
  Clock::time_point start_, last_;
  int lines_ = 0;
};

// The smallest angle (degrees) of a triangle with circumradius / shortest edge = ratio: sin(theta) = 1 / (2 ratio).
double angle_from_radius_edge(double ratio);

// "12.3 ms", "3.42 s", "2 min 5 s": short and readable.
std::string format_seconds(double s);

}  // namespace gdmr
