// Ctrl-C (SIGINT) for the gdmr program: the first one asks the run to stop at the end of the current refinement
// iteration (the progress callback returns false) and the program to exit with status 130 (128 + SIGINT, what
// shells expect) without leaving output files behind; a second one ends the program at once.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace gdmr {

void install_interrupt_handler();
bool interrupted();

// Thrown by run_job once an interrupt was seen; main() turns it into exit status 130.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// Throws Interrupted after removing `written` (files of this run) when an interrupt was seen.
void stop_if_interrupted(const std::vector<std::string>& written = {});

}  // namespace gdmr
