#!/usr/bin/env bash
# One device call (about 9 minutes, every step under `timeout`) for everything a session needs measured on a GPU,
# in the order of what matters most (a cut-short call returns what it has in $OUT):
#  1. every vulkan / cuda test case on this build (bit-identical meshes, staged transfers, resident loop);
#  2. Lake Superior -q30 in the resident loop at ~1M and ~16M triangles, this build then the baseline (.devbin/bench_backends_base,
#     the build the change is measured against): end to end, GPU passes, fetch, peak device bytes per triangle;
#  3. the CLI end to end (device creation included) at -a20 .. -a0.08 on cpu, cuda and vulkan, and what auto chose;
#  4. the paper's six domains at -q30, host and device MIS, vulkan and cuda;
#  5. ~110M triangles, this build then the baseline; ~64M and ~256M (and GDMR_LARGEST_AREA) this build;
#  6. bench/vs_triangle.py on cuda (the quality rows up to -q34 and area rows), for the GPU time column.
# Expects .devbin/ (scripts/make-device-bundle.sh, plus bench_backends_base) and .gl/. Results in $OUT, all of them
# also in $OUT/results.tgz (a device call returns at most 8 files).
# Knobs: T_TESTS (seconds for step 1, 0 skips it), TESTS_ONLY=1, SKIP_BASE=1, SKIP_PAPER=1, SKIP_VS_TRIANGLE=1,
# SKIP_BASE_110=1 (no baseline at 110M), VS_FIRST=1 (step 6 right after step 2, for a call with little device time left), SCALE_ONLY=1 (only the
# GDMR_LARGEST_AREA run, in GDMR_LARGEST_SECONDS, on LARGEST_BACKENDS: the largest mesh a card holds),
# REPEAT_16M=1 (the 1M/16M pair twice, for the spread), VK_MEMORY=0 (skips bench_vk_memory), VK_VARIANTS_110 (see
# below), ENV_VARIANTS_110 (see below), SKIP_CROSSOVER=1 (step 3), SKIP_64_256=1, VK_LARGE_DIAG=1 (only the
# diagnosis of Vulkan at 350M-502M, after the tests), PAPER_BACKENDS / PAPER_MIS (step 4's --backends / --mis),
# PAPER_ENV_VARIANTS (see step 4), EXTRA_AREAS (more Lake Superior sizes after step 2, with the baseline).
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
if [ "${VK_MEMORY:-1}" = 1 ] && [ -x ./.devbin/bench_vk_memory ]; then
  # Vulkan allocation cost and passes through buffers below / above 4 GiB, per allocation variant (issue 17).
  for variant in "" shared; do
    echo "== bench_vk_memory '$variant' $(date -u +%T)"
    GDMR_VK_ALLOCATION=$variant timeout 60 ./.devbin/bench_vk_memory 6 >> "$out/vk_memory.txt" 2>&1
    echo "exit $?"
  done
  grep -E "allocate|GiB, .*(stream|gather)" "$out/vk_memory.txt" | grep -E "allocate (1|6)|6.00 GiB, .*at (0|5)" | head -40
fi
common=(--mis device --batch 8 --check-distinct --cgal-max-triangles 0 --cpu-max-triangles 0)
bench() {  # bench NAME BUILD SECONDS AREA...   (BENCH_BACKENDS: cuda,vulkan unless set)
  local name=$1 build=$2 secs=$3 bin=./.devbin/bench_backends
  shift 3
  [ "$build" = base ] && bin=./.devbin/bench_backends_base
  echo "== $name $build $(date -u +%T)"
  timeout "$secs" "$bin" assets/lake_superior.poly 30 "$@" --backends "${BENCH_BACKENDS:-cuda,vulkan}" "${common[@]}" \
    --csv "$out/${name}_$build.csv" > "$out/${name}_$build.md" 2>&1
  echo "exit $?"; grep -E "^\|" "$out/${name}_$build.md" | tail -4
}
vs_triangle() {
  if [ "${SKIP_VS_TRIANGLE:-0}" != 1 ] && command -v python3 >/dev/null; then
    echo "== vs_triangle cuda $(date -u +%T)"  # the GPU time column of the table against Triangle 1.6
    timeout 80 python3 bench/vs_triangle.py --gdmr ./.devbin/gdmr --backend cuda --timeout 15 --jobs 4 \
      --switches=-pq20.7,-pq30,-pq33,-pq34,-pq30a1,-pq33a1,-pq30a0.0001,-pq33a0.0001,-pq30a0.01,-pq33a0.01 \
      --csv "$out/vs_triangle_cuda.csv" > "$out/vs_triangle_cuda.md" 2> "$out/vs_triangle_cuda.err"
    echo "vs_triangle exit $?"; tail -1 "$out/vs_triangle_cuda.err"
  fi
}
pack() {  # Only 8 files come back from a device call (its README): everything in one archive, beside run.log.
  # Written to /tmp first ("file changed as we read it" otherwise), then the loose files go: they would crowd out
  # the archive, as they did in run 6.
  tar czf /tmp/results.tgz -C "$out" --exclude results.tgz --exclude run.log . && mv /tmp/results.tgz "$out/" &&
    find "$out" -type f ! -name results.tgz ! -name run.log -delete && echo "results in $out/results.tgz"
}
if [ "${VK_LARGE_DIAG:-0}" = 1 ]; then
  # Vulkan past 254M triangles (issue 17, docs/BENCHMARKS.md run 15: 502M stalls in one batch): the CLI on Vulkan
  # alone, every line time-stamped, GDMR_TRACE_GROWTH on, at ~350M in the resident loop, at 502M with one
  # iteration per batch (which iteration stalls), and at 502M with the host driving each pass.
  for spec in "v350 45 -pq30a0.00036" "v502_batch1 40 -pq30a0.00025 --batch 1" "v502_passes 75 -pq30a0.00025 --loop passes"; do
    # shellcheck disable=SC2086  # the spec is split on purpose
    set -- $spec
    name=$1 secs=$2
    shift 2
    echo "== $name $(date -u +%T)"
    GDMR_TRACE_GROWTH=1 timeout "$secs" ./.devbin/gdmr -VV -NEP --no-coarsen --backend vulkan --mis device "$@" \
      assets/lake_superior.poly 2>&1 | while IFS= read -r l; do echo "$(date +%T.%N | cut -c1-12) $l"; done > "$out/$name.log"
    echo "exit ${PIPESTATUS[0]}"; grep -vE "^.{13}(alloc|free) " "$out/$name.log" | tail -3
  done
  pack
  exit 0
fi
if [ "${SCALE_ONLY:-0}" = 1 ]; then
  # shellcheck disable=SC2086  # several areas may be given, space-separated
  BENCH_BACKENDS="${LARGEST_BACKENDS:-cuda,vulkan}" bench lake_largest new "${GDMR_LARGEST_SECONDS:-400}" $GDMR_LARGEST_AREA
  pack
  exit 0
fi
# In the order of what matters most: whatever a cut-short call leaves in $OUT comes back.
bench lake_1m_16m new 70 0.125 0.0079
[ "${SKIP_BASE:-0}" = 1 ] || bench lake_1m_16m base 70 0.125 0.0079
if [ "${REPEAT_16M:-0}" = 1 ]; then  # a second pair, for the run-to-run spread
  bench lake_1m_16m_again new 70 0.125 0.0079
  [ "${SKIP_BASE:-0}" = 1 ] || bench lake_1m_16m_again base 70 0.125 0.0079
fi
# EXTRA_AREAS="0.005 ...": more sizes (Lake Superior -a), this build then the baseline.
if [ -n "${EXTRA_AREAS:-}" ]; then
  # shellcheck disable=SC2086  # several areas, space-separated
  bench lake_extra new 80 $EXTRA_AREAS
  # shellcheck disable=SC2086
  [ "${SKIP_BASE:-0}" = 1 ] || bench lake_extra base 80 $EXTRA_AREAS
fi
[ "${VS_FIRST:-0}" = 1 ] && vs_triangle
[ "${SKIP_CROSSOVER:-0}" = 1 ] || echo "== crossover: the CLI end to end (device creation included), wall seconds $(date -u +%T)"
[ "${SKIP_CROSSOVER:-0}" = 1 ] || for a in 20 5 1.25 0.3 0.08; do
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
  timeout 100 ./.devbin/bench_paper_table --backends "${PAPER_BACKENDS:-vulkan,cuda}" --mis "${PAPER_MIS:-host,device}" \
    --stops q30 --min-seconds 0.2 --csv "$out/paper_q30_device.csv" > "$out/paper_q30_device.md" 2>&1
  echo "exit $?"; tail -30 "$out/paper_q30_device.md"
  # PAPER_ENV_VARIANTS="GDMR_CUDA_BLOCK_LOOP_TRIANGLES=0 ...": the same table again once per NAME=VALUE setting.
  for setting in ${PAPER_ENV_VARIANTS:-}; do
    echo "== paper six q30, $setting $(date -u +%T)"
    tag=${setting//[^A-Za-z0-9]/_}
    (export "$setting"; timeout 60 ./.devbin/bench_paper_table --backends "${PAPER_BACKENDS:-vulkan,cuda}" \
      --mis "${PAPER_MIS:-host,device}" --stops q30 --min-seconds 0.2 --csv "$out/paper_q30_$tag.csv" > "$out/paper_q30_$tag.md" 2>&1)
    echo "exit $?"; grep -E "^\| .* q30 " "$out/paper_q30_$tag.md" | cut -d'|' -f2,4,6,10,13,14,15 | head -30
  done
fi
bench lake110 new 100 0.00115
[ "${SKIP_BASE:-0}" = 1 ] || [ "${SKIP_BASE_110:-0}" = 1 ] || bench lake110 base 100 0.00115
# VK_VARIANTS_110=shared: Vulkan at 110M once per GDMR_VK_ALLOCATION variant, growth traced.
# ENV_VARIANTS_110="GDMR_TRANSFER_THREADS=16 ...": CUDA at 110M once per NAME=VALUE setting.
for setting in ${ENV_VARIANTS_110:-}; do
  (export "$setting"; BENCH_BACKENDS=cuda bench "lake110_${setting//[^A-Za-z0-9]/_}" new 60 0.00115)
done
for variant in ${VK_VARIANTS_110:-}; do
  GDMR_VK_ALLOCATION=$variant GDMR_TRACE_GROWTH=1 BENCH_BACKENDS=vulkan bench "lake110_vk_$variant" new 60 0.00115
done
[ "${SKIP_64_256:-0}" = 1 ] || bench lake64 new 70 0.00197
[ "${SKIP_64_256:-0}" = 1 ] || bench lake256 new 120 0.000493
[ -n "${GDMR_LARGEST_AREA:-}" ] && BENCH_BACKENDS="${LARGEST_BACKENDS:-cuda,vulkan}" bench lake_largest new "${GDMR_LARGEST_SECONDS:-150}" "$GDMR_LARGEST_AREA"
[ "${VS_FIRST:-0}" = 1 ] || vs_triangle
echo "== end $(date -u +%T)"
pack
