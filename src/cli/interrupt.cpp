#include "interrupt.h"

#include <csignal>
#include <cstdio>

namespace gdmr {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_sigint(int) {
  g_interrupted = 1;
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C is not caught: it ends the program
}

}  // namespace

void install_interrupt_handler() { std::signal(SIGINT, on_sigint); }

bool interrupted() { return g_interrupted != 0; }

void stop_if_interrupted(const std::vector<std::string>& written) {
  if (!interrupted()) return;
  for (const std::string& f : written) std::remove(f.c_str());
  throw Interrupted();
}

}  // namespace gdmr
