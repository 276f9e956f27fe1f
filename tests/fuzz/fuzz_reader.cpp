// libFuzzer target: the .poly reader and the PSLG validation. Any input must either be accepted or refused with
// an InputError; anything else (a crash, a sanitizer report, another exception) is a bug.
#include "core/error.h"
#include "fuzz_common.h"
#include "io/poly_reader.h"
#include "io/pslg_validate.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = gdmr::fuzz::scratch_file(data, size, ".poly");
  try {
    gdmr::Pslg p = gdmr::read_pslg(path);
    std::vector<std::string> warnings;
    gdmr::validate_pslg(p, warnings);
  } catch (const gdmr::InputError&) {
  }
  return 0;
}
