// Errors the user caused (bad input, impossible requests) carry a message already formatted as
// "file:line: what is wrong"; the CLI prints it and exits non-zero. Internal bugs use assertions instead.
#pragma once
#include <stdexcept>
#include <string>

#include "pslg.h"

namespace gdmr {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A resource limit (Steiner cap, memory budget) stopped the run.
class LimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line: msg" when the line is known, "file: msg" otherwise.
inline std::string where(const SourceLine& s) {
  if (s.file.empty()) return "<input>";
  return s.line > 0 ? s.file + ":" + std::to_string(s.line) : s.file;
}
[[noreturn]] inline void input_error(const SourceLine& s, const std::string& msg) {
  throw InputError(where(s) + ": " + msg);
}

}  // namespace gdmr
