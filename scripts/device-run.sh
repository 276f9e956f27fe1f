#!/usr/bin/env bash
# One call on a GPU machine (an estimated 7-8 minutes on an H100 host, every step under `timeout`): the GPU test
# suites, then the issue's comparison on Lake Superior -q30 at 1.6M, 3.9M and 15.7M triangles: Vulkan, CUDA and the
# serial reference, each with the host MIS, the device MIS in the GPU-resident loop and the device MIS driven pass by
# pass by the host, plus CGAL up to 5M triangles; end to end, with triangles per second, device bytes per triangle, the
# checker's time and the per-pass profile. The scale series (1M-110M triangles, both domains) is
# scripts/device-scale-run.sh, a second call.
# Results go to $OUT (or out/device): gpu_tests.log, backends.csv, backends.md, gpu.txt (and mis_sizes.csv with
# GDMR_MIS_SIZES=1). Expects .devbin/ from scripts/make-device-bundle.sh and, where the machine has no Vulkan
# loader, the loader packages in .gl/. Knobs: GDMR_TEST_SECONDS, GDMR_BENCH_SECONDS (step limits), GDMR_BATCH
# (iterations per submit of the resident loop), GDMR_CGAL_MAX.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/device}"
. scripts/device-env.sh  # loader, library path, driver, gpu.txt
# Most tests find assets/ and tests/data/ through the absolute source path compiled into the binary (the dev
# machines build in /work/main): make that path resolve on this machine too.
timeout "${GDMR_TEST_SECONDS:-200}" ./.devbin/gdmr_tests --gtest_filter='*vulkan*:*Vk*:*cuda*:*Cuda*' > "$out/gpu_tests.log" 2>&1
echo "gdmr_tests exit $?"
grep -E "FAILED|PASSED|SKIPPED" "$out/gpu_tests.log" | tail -20
# host: the paper's greedy MIS on the host; device: claim passes in the GPU-resident loop (rows */device-mis);
# device-passes: the same claim rule, the host driving each pass (rows */device-passes). --check-distinct: one exact
# check per mesh (the device-mis and device-passes meshes, and the serial ones, are bit-identical to the first of their
# rule; the rows say so). The serial reference runs both rules (its device-rule run is the same mesh as the GPU's).
timeout "${GDMR_BENCH_SECONDS:-330}" ./.devbin/bench_backends assets/lake_superior.poly 30 0.08 0.032 0.008 \
  --backends vulkan,cuda,cpu --mis host,device,device-passes --batch "${GDMR_BATCH:-8}" --check-distinct \
  --cgal-max-triangles "${GDMR_CGAL_MAX:-5000000}" --csv "$out/backends.csv" | tee "$out/backends.md"
echo "bench_backends exit ${PIPESTATUS[0]}"
# Optional: the device-side MIS's set sizes next to the host greedy MIS's on the same candidates (untimed serial runs).
if [ "${GDMR_MIS_SIZES:-0}" = 1 ]; then
  timeout 120 ./.devbin/bench_backends assets/lake_superior.poly 30 0.08 0.032 --backends none --cgal-max-triangles 0 \
    --csv /dev/null --mis-sizes "$out/mis_sizes.csv" | tee "$out/mis_sizes.md"
fi
