#!/usr/bin/env bash
# The shortest useful GPU check, for a session with little device time left (about 5 minutes): every vulkan / cuda
# test case, then Lake Superior -q30 at about 16M and 110M triangles in the resident loop on this build (end to
# end, fetch, peak device bytes per triangle). scripts/device-final-run.sh is the full one (baseline, vs_triangle).
# Expects .devbin/ (scripts/make-device-bundle.sh) and .gl/. Results in $OUT.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/device}"
. scripts/device-env.sh
echo "== tests $(date -u +%T)"
timeout "${T_TESTS:-120}" ./.devbin/gdmr_tests --gtest_filter='*vulkan*:*Vk*:*cuda*:*Cuda*:GpuTransfer.*' > "$out/gpu_tests.log" 2>&1
echo "gdmr_tests exit $?"; grep -E "^\[  FAILED|PASSED|SKIPPED \]|tests ran" "$out/gpu_tests.log" | tail -25
common=(--mis device --batch 8 --check-distinct --cgal-max-triangles 0 --cpu-max-triangles 0)
for run in "lake16 0.0079 50" "lake110 0.00115 ${T_LARGE:-90}"; do
  set -- $run
  echo "== $1 $(date -u +%T)"
  timeout "$3" ./.devbin/bench_backends assets/lake_superior.poly 30 "$2" --backends cuda,vulkan "${common[@]}" \
    --csv "$out/$1_new.csv" > "$out/$1_new.md" 2>&1
  echo "exit $?"; tail -6 "$out/$1_new.md"
done
echo "== end $(date -u +%T)"
