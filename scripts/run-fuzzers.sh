#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -fsanitize=fuzzer,address,undefined) in build-fuzz/ and runs each for a
# bounded, reproducible number of inputs from the corpus in tests/fuzz/ (fixed seed), so CI gives the same
# verdict every time. Usage: scripts/run-fuzzers.sh [runs per target, default 2000]
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-2000}"
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DGDMR_BUILD_FUZZERS=ON -DGDMR_BUILD_TESTS=OFF -DGDMR_BUILD_BENCH=OFF -DGDMR_WITH_VULKAN=OFF -DGDMR_WITH_VIEWER=OFF \
  -DGDMR_WITH_CUDA=OFF > build-fuzz.log
cmake --build build-fuzz -j2 --target fuzz_reader fuzz_refine
for t in reader refine; do
  work="build-fuzz/corpus_$t"
  rm -rf "$work" && mkdir -p "$work" && cp tests/fuzz/corpus_reader/* "$work/"
  echo "fuzz_$t: $runs runs, seed 1"
  build-fuzz/tests/fuzz/fuzz_$t -seed=1 -runs="$runs" -max_len=4096 -timeout=20 "$work" 2>&1 | tail -3
done
echo "fuzzers: no crash"
