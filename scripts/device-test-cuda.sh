#!/usr/bin/env bash
# Runs the CUDA backend's tests on a machine with an NVIDIA GPU. Run from the repository root after building
# (cmake -S . -B build -G Ninja && cmake --build build); GDMR_TEST_BIN names another test binary.
# The tests read this checkout's assets/ (GDMR_ASSETS_DIR), wherever the binary was built.
set -euo pipefail
bin=${GDMR_TEST_BIN:-build/tests/gdmr_tests}
if [[ ! -x "$bin" ]]; then
  echo "device-test-cuda: no test binary at $bin (build first, or set GDMR_TEST_BIN)" >&2
  exit 2
fi
if command -v nvidia-smi >/dev/null 2>&1; then
  nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader || true
fi
export GDMR_ASSETS_DIR=${GDMR_ASSETS_DIR:-$PWD/assets}
exec "$bin" --gtest_filter='*Cuda*' "$@"
