// Shared by the fuzz targets: the reader takes paths, so each input is written to one scratch file per process.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace gdmr::fuzz {

// Writes the input to a per-process scratch file with the given suffix and returns its path.
inline std::string scratch_file(const uint8_t* data, size_t size, const char* suffix) {
  static const std::string path = "/tmp/gdmr_fuzz_" + std::to_string(getpid()) + suffix;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

}  // namespace gdmr::fuzz
