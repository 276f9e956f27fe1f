#!/usr/bin/env bash
# One device call (about 9 minutes, every step under `timeout`) for everything a session needs measured on a GPU:
#  1. every vulkan / cuda test case on this build (bit-identical meshes, staged transfers, resident loop);
#  2. Lake Superior -q30 in the resident loop at ~1M, ~16M and ~110M triangles, the baseline build (8af161e, before
#     issues 14 and 17) and this build in the same call: end to end, GPU passes, fetch, peak device bytes/triangle;
#  3. this build alone at ~64M and ~256M (and the largest that fits: GDMR_LARGEST_AREA);
#  4. the paper's six domains at -q30 in the resident loop (device MIS) and host MIS, vulkan and cuda.
# Expects .devbin/ (scripts/make-device-bundle.sh, plus bench_backends_base) and .gl/. Results in $OUT.
# Knobs: T_TESTS (seconds for step 1, 0 skips it), TESTS_ONLY=1, SKIP_BASE=1, SKIP_PAPER=1.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/device}"
. scripts/device-env.sh
{ nproc; free -g | head -2; echo "THP: $(cat /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null)"; } >> "$out/gpu.txt"
if [ "${T_TESTS:-150}" != 0 ]; then
  echo "== tests $(date -u +%T)"
  timeout "${T_TESTS:-150}" ./.devbin/gdmr_tests --gtest_filter='*vulkan*:*Vk*:*cuda*:*Cuda*:GpuTransfer.*:*Resident*:*DeviceMis*' > "$out/gpu_tests.log" 2>&1
  echo "gdmr_tests exit $?"; grep -E "^\[  FAILED|PASSED|SKIPPED \]|tests ran" "$out/gpu_tests.log" | tail -25
fi
[ "${TESTS_ONLY:-0}" = 1 ] && exit 0
common=(--mis device --batch 8 --check-distinct --cgal-max-triangles 0 --cpu-max-triangles 0)
bench() {  # bench NAME BUILD SECONDS AREA...
  local name=$1 build=$2 secs=$3 bin=./.devbin/bench_backends
  shift 3
  [ "$build" = base ] && bin=./.devbin/bench_backends_base
  echo "== $name $build $(date -u +%T)"
  timeout "$secs" "$bin" assets/lake_superior.poly 30 "$@" --backends cuda,vulkan "${common[@]}" \
    --csv "$out/${name}_$build.csv" > "$out/${name}_$build.md" 2>&1
  echo "exit $?"; grep -E "^\|" "$out/${name}_$build.md" | tail -4
}
# In the order of what matters most: whatever a cut-short call leaves in $OUT comes back.
bench lake_1m_16m new 70 0.125 0.0079
[ "${SKIP_BASE:-0}" = 1 ] || bench lake_1m_16m base 70 0.125 0.0079
echo "== crossover: the CLI end to end (device creation included), wall seconds $(date -u +%T)"
for a in 20 5 1.25 0.3 0.08; do
  timeout 60 ./.devbin/gdmr -V -pq30a$a --backend auto --output /tmp/xover assets/lake_superior.poly | grep -E "^(backend|refine) " | tee -a "$out/crossover.txt"
  for be in cpu cuda vulkan; do
    mis=(); [ "$be" != cpu ] && mis=(--mis device)
    t0=$(date +%s.%N); timeout 60 ./.devbin/gdmr -Q -pq30a$a --backend $be "${mis[@]}" --output /tmp/xover assets/lake_superior.poly --stats /tmp/xover.json
    rc=$?; t1=$(date +%s.%N)
    tri=$(grep -o '"triangles": *[0-9]*' /tmp/xover.json 2>/dev/null | head -1 | grep -o '[0-9]*$')
    echo "crossover a=$a backend=$be rc=$rc triangles=$tri seconds=$(awk "BEGIN { print $t1 - $t0 }")" | tee -a "$out/crossover.txt"
  done
done
if [ "${SKIP_PAPER:-0}" != 1 ]; then
  echo "== paper six q30 $(date -u +%T)"
  timeout 100 ./.devbin/bench_paper_table --backends vulkan,cuda --mis host,device --stops q30 --min-seconds 0.2 \
    --csv "$out/paper_q30_device.csv" > "$out/paper_q30_device.md" 2>&1
  echo "exit $?"; tail -30 "$out/paper_q30_device.md"
fi
bench lake110 new 100 0.00115
[ "${SKIP_BASE:-0}" = 1 ] || bench lake110 base 100 0.00115
bench lake64 new 70 0.00197
bench lake256 new 120 0.000493
[ -n "${GDMR_LARGEST_AREA:-}" ] && bench lake_largest new 150 "$GDMR_LARGEST_AREA"
echo "== end $(date -u +%T)"
