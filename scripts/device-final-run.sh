#!/usr/bin/env bash
# One device call covering issues 14 and 17 on the merged build, under 8 minutes, every step under `timeout`:
#  1. every vulkan / cuda test case (bit-identical meshes with the new point rules; staged transfers);
#  2. Lake Superior -q30 -a0.0079 (about 16M triangles) in the resident loop, the baseline build (8af161e, before
#     both issues) and this build in the same call: end to end, fetch, peak device bytes per triangle;
#  3. Lake Superior -q30 -a0.00115 (about 110M triangles), this build only (the baseline's figure is run 4's);
#  4. bench/vs_triangle.py on cuda (the quality rows up to -q34 and area rows), for the GPU time column.
# Expects .devbin/ (scripts/make-device-bundle.sh, plus bench_backends_base) and .gl/. Results in $OUT.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/device}"
. scripts/device-env.sh
echo "== tests $(date -u +%T)"
timeout "${T_TESTS:-160}" ./.devbin/gdmr_tests --gtest_filter='*vulkan*:*Vk*:*cuda*:*Cuda*:GpuTransfer.*' > "$out/gpu_tests.log" 2>&1
echo "gdmr_tests exit $?"; grep -E "^\[  FAILED|PASSED|SKIPPED \]|tests ran" "$out/gpu_tests.log" | tail -25
common=(--mis device --batch 8 --check-distinct --cgal-max-triangles 0 --cpu-max-triangles 0)
for build in base new; do
  bin=./.devbin/bench_backends; [ "$build" = base ] && bin=./.devbin/bench_backends_base
  echo "== lake16 $build $(date -u +%T)"
  timeout 60 "$bin" assets/lake_superior.poly 30 0.0079 --backends cuda,vulkan "${common[@]}" --csv "$out/lake16_$build.csv" > "$out/lake16_$build.md" 2>&1
  echo "exit $?"; tail -6 "$out/lake16_$build.md"
done
echo "== lake110 new $(date -u +%T)"
timeout "${T_LARGE:-110}" ./.devbin/bench_backends assets/lake_superior.poly 30 0.00115 --backends cuda,vulkan "${common[@]}" --csv "$out/lake110_new.csv" > "$out/lake110_new.md" 2>&1
echo "exit $?"; tail -6 "$out/lake110_new.md"
if command -v python3 >/dev/null; then
  echo "== vs_triangle cuda $(date -u +%T)"
  timeout 80 python3 bench/vs_triangle.py --gdmr ./.devbin/gdmr --backend cuda --timeout 15 --jobs 4 \
    --switches=-pq20.7,-pq30,-pq33,-pq34,-pq30a1,-pq33a1,-pq30a0.0001,-pq33a0.0001,-pq30a0.01,-pq33a0.01 \
    --csv "$out/vs_triangle_cuda.csv" > "$out/vs_triangle_cuda.md" 2> "$out/vs_triangle_cuda.err"
  echo "vs_triangle exit $?"; tail -1 "$out/vs_triangle_cuda.err"
fi
echo "== end $(date -u +%T)"
