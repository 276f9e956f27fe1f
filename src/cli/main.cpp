// gdmr command line: see docs/CLI.md. Parsing lives in api/cli_options.cpp (shared with the viewer), the pipeline
// in run_job.cpp; this file
// only maps what went wrong onto the documented exit statuses, so no exception ever escapes as a crash.
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "api/backend_select.h"
#include "api/cli_options.h"
#include "interrupt.h"
#include "core/error.h"
#include "run_job.h"

int main(int argc, char** argv) {
  using namespace gdmr;
  std::ios::sync_with_stdio(false);
  try {
    const CliOptions o = parse_command_line(std::vector<std::string>(argv + 1, argv + argc));
    if (o.help) {
      std::cout << usage_text();
      return 0;
    }
    if (o.version) {
      std::cout << version_text();
      return 0;
    }
    if (o.list_devices) {
      std::cout << list_devices_text();
      return 0;
    }
    install_interrupt_handler();
    const int status = run_job(o, std::cout, std::cerr);
    std::cout.flush();
    return status;
  } catch (const Interrupted&) {
    std::cerr << "gdmr: interrupted\n";
    return 130;
  } catch (const UsageError& e) {
    std::cerr << "gdmr: " << e.what() << '\n';
    return 2;
  } catch (const InputError& e) {
    std::cerr << "gdmr: " << e.what() << '\n';
    return 1;
  } catch (const LimitError& e) {
    std::cerr << "gdmr: limit reached: " << e.what() << '\n';
    return 4;
  } catch (const std::bad_alloc&) {
    std::cerr << "gdmr: out of memory\n";
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "gdmr: internal error: " << e.what() << '\n';
    return 4;
  } catch (...) {
    std::cerr << "gdmr: internal error (unknown exception)\n";
    return 4;
  }
}
