#!/usr/bin/env bash
# One device call for issue 17 (the fetch, Vulkan buffer growth, device memory per triangle), under 8 minutes,
# every step under `timeout`. Runs from the repository root of the device's copy, with .dev17/ carried:
#   .dev17/base/bench_backends  the build of the commit before (the baseline, rerun in the same call)
#   .dev17/new/{bench_backends,gdmr_tests,gdmr}  this branch's build
#   .dev17/lib/                 libgmp, libmpfr
# In order: the GPU tests this work touches (new build), then Lake Superior -q30 at ~1M and ~16M and ~110M triangles
# in the resident loop, baseline then new at each size, then the square with holes at ~16M and ~64M (new only).
# Results in $OUT: gpu.txt, tests.log, lake_{base,new}.csv/.md, large_{base,new}.csv/.md, square_new.csv/.md.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-/tmp/out17}"
mkdir -p "$out"
export LD_LIBRARY_PATH="$PWD/.dev17/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export GDMR_ASSETS_DIR="$PWD/assets"
if [ -f /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json ] && ! ls /usr/share/vulkan/icd.d 2>/dev/null | grep -qi nvidia; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
baked=$(cat .dev17/new/source_dir 2>/dev/null || echo /work/wt17)
if [ ! -e "$baked/assets" ]; then mkdir -p "$(dirname "$baked")" && ln -sfn "$PWD" "$baked"; fi
{ nvidia-smi --query-gpu=name,memory.total,driver_version --format=csv,noheader; nproc; free -g | head -2;
  echo "THP: $(cat /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null)"; ./.dev17/new/gdmr --list-devices; } > "$out/gpu.txt" 2>&1
cat "$out/gpu.txt"
# Knobs for a short lease: T17_TEST_SECONDS (0: no tests), T17_TEST_FILTER, T17_LAKE_AREAS, T17_SQUARE=0.
if [ "${T17_TEST_SECONDS:-60}" != 0 ]; then
  echo "== tests $(date -u +%T)"
  timeout "${T17_TEST_SECONDS:-60}" ./.dev17/new/gdmr_tests \
    --gtest_filter="${T17_TEST_FILTER:-GpuTransfer.*:*ResidentRuns*:*ResidentLoop*:*DeviceMis*:*CudaPasses*:*CudaRefine*:*VkPasses*}" \
    > "$out/tests.log" 2>&1
  echo "gdmr_tests exit $?"; grep -E "^\[  (FAILED|PASSED|  OK) |tests ran" "$out/tests.log" | tail -40
fi
common=(--mis device --batch 8 --check-distinct --cgal-max-triangles 0)
bench() {  # bench NAME BUILD SECONDS ARGS...
  local name=$1 build=$2 secs=$3
  shift 3
  echo "== $name $build (limit $secs s) $(date -u +%T)"
  timeout "$secs" ./.dev17/$build/bench_backends "$@" "${common[@]}" --csv "$out/${name}_$build.csv" | tee -a "$out/${name}_$build.md"
  echo "== $name $build: exit ${PIPESTATUS[0]} $(date -u +%T)"
}
for build in base new; do bench lake $build 60 assets/lake_superior.poly 30 ${T17_LAKE_AREAS:-0.125 0.0079} --backends vulkan,cuda; done
for build in base new; do bench large $build 110 assets/lake_superior.poly 30 0.00115 --backends vulkan,cuda; done
[ "${T17_SQUARE:-1}" = 1 ] && bench square new 70 assets/square_holes.poly 30 8e-8 2e-8 --backends vulkan,cuda
free -g | head -2
