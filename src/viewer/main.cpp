// gdmr-viewer: watch Delaunay refinement run, one iteration per frame, drawn straight from the GPU's buffers.
// Exit status, as the CLI's where they overlap: 0 done, 1 bad input file, 2 bad command line, 3 --check failed,
// 4 anything else, 5 no display or no usable Vulkan device (a test treats that as "skip").
#include <cstdio>
#include <string>
#include <vector>

#include "api/cli_options.h"
#include "app.h"
#include "core/error.h"
#include "gpu_device.h"
#include "viewer_args.h"

int main(int argc, char** argv) {
  using namespace gdmr;
  ViewerArgs args;
  try {
    args = parse_viewer_args(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "gdmr-viewer: %s\n", e.what());
    return 2;
  }
  if (args.help) {
    std::fputs(viewer_usage_text().c_str(), stdout);
    return 0;
  }
  if (args.version) {
    std::printf("gdmr-viewer %s\n", GDMR_VERSION);
    return 0;
  }
  try {
    App app(std::move(args));
    return app.run();
  } catch (const EnvironmentError& e) {
    std::fprintf(stderr, "gdmr-viewer: %s\n", e.what());
    return 5;
  } catch (const InputError& e) {
    std::fprintf(stderr, "gdmr-viewer: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gdmr-viewer: error: %s\n", e.what());
    return 4;
  }
}
