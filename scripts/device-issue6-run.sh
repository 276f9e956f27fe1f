#!/usr/bin/env bash
# One call on a GPU machine (under 10 minutes, every step under `timeout`): what issue 6 measures, when device time
# allows only one call. In order:
#   1. the CUDA test suites (the Vulkan ones ran on this card in the previous call of scripts/device-run.sh's kind);
#   2. Lake Superior -q30 at 1.6M, 3.9M and 15.7M triangles: Vulkan and CUDA with the host MIS, the device MIS in the
#      GPU-resident loop, and the device MIS driven pass by pass;
#   3. Lake Superior at ~110M with the resident loop (the >= 100M run, checked);
#   4. the serial reference (host MIS, the paper's) at the sizes of step 2;
#   5. the rest of the scale series with the resident loop (Vulkan, CUDA): Lake Superior at ~64M, the square with 50
#      holes at ~1M, 4M, 16M and 64M.
# The order puts first what a lease cut short must not lose.
# Every mesh goes through the exact checker once (--check-distinct). Results in $OUT: backends.csv/.md (step 2),
# scale.csv and scale_*.md (step 3), gpu.txt, cuda_tests.log. Expects .devbin/ (scripts/make-device-bundle.sh) and
# .gl/ as scripts/device-run.sh.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/device}"
. scripts/device-env.sh
b=./.devbin/bench_backends
batch="${GDMR_BATCH:-8}"
# Knobs for a short device lease: GDMR_TEST_SECONDS=0 skips the tests; GDMR_LAKE_AREAS / GDMR_SERIAL_AREAS /
# GDMR_SQUARE_AREAS pick the sizes (defaults below).
lake_areas=${GDMR_LAKE_AREAS:-0.08 0.032 0.008}
if [ "${GDMR_TEST_SECONDS:-70}" != 0 ]; then
  echo "== cuda tests $(date -u +%T)"
  timeout "${GDMR_TEST_SECONDS:-70}" ./.devbin/gdmr_tests --gtest_filter='*cuda*:*Cuda*' > "$out/cuda_tests.log" 2>&1
  echo "gdmr_tests exit $?"; grep -E "FAILED|PASSED" "$out/cuda_tests.log" | tail -12
fi
echo "== lake comparison $(date -u +%T)"
timeout "${GDMR_BENCH_SECONDS:-130}" $b assets/lake_superior.poly 30 $lake_areas --backends vulkan,cuda \
  --mis host,device,device-passes --batch "$batch" --check-distinct --cgal-max-triangles 0 --csv "$out/backends.csv" \
  | tee "$out/backends_gpu.md"
common=(--mis device --batch "$batch" --check-distinct --cgal-max-triangles 0 --csv "$out/scale.csv")
step() {  # step NAME SECONDS bench_backends arguments...
  local name=$1 secs=$2
  shift 2
  echo "== $name (limit ${secs} s) $(date -u +%T)"
  timeout "$secs" $b "$@" "${common[@]}" | tee "$out/scale_$name.md"
  echo "== $name: exit ${PIPESTATUS[0]} $(date -u +%T)"
}
step lake_110m "${GDMR_LARGE_SECONDS:-120}" assets/lake_superior.poly 30 0.00115 --backends vulkan,cuda
echo "== serial reference $(date -u +%T)"
timeout "${GDMR_SERIAL_SECONDS:-100}" $b assets/lake_superior.poly 30 ${GDMR_SERIAL_AREAS:-$lake_areas} --backends cpu --mis host \
  --check-distinct --cgal-max-triangles 0 --csv "$out/backends.csv" | tee "$out/backends_cpu.md"
step lake_64m 60 assets/lake_superior.poly 30 0.00197 --backends vulkan,cuda
step square_series 90 assets/square_holes.poly 30 ${GDMR_SQUARE_AREAS:-1.3e-6 3.2e-7 8e-8 2e-8} --backends vulkan,cuda
free -g | head -2
