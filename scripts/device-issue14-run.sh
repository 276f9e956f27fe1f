#!/usr/bin/env bash
# One call on a GPU machine for issue 14 (point rules), every step under `timeout`, about 7 minutes on an H100 host:
#  1. the GPU test suites (every vulkan / cuda case, among them TinyAngles and PointRulesOnBackends: bit-identical
#     meshes to the serial reference with off-centres, lenses and the non-convergence stop);
#  2. speed per triangle of the GPU-resident loop on Lake Superior -q30 -a0.008 (about 16M triangles), this build
#     against the baseline build (.devbin/bench_backends_base, the commit before the point rules) in the same call;
#  3. bench/vs_triangle.py on the GPU backends (-q30/-q33/-q34 and the area rows up to 400k triangles).
# Results go to $OUT (or out/device). Expects .devbin/ from scripts/make-device-bundle.sh (plus bench_backends_base)
# and the Vulkan loader packages in .gl/.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/device}"
. scripts/device-env.sh
baked=$(cat .devbin/source_dir 2>/dev/null || echo /work/main)
if [ ! -e "$baked/assets" ]; then mkdir -p "$(dirname "$baked")" && ln -sfn "$PWD" "$baked"; fi
timeout "${GDMR_TEST_SECONDS:-170}" ./.devbin/gdmr_tests --gtest_filter='*vulkan*:*Vk*:*cuda*:*Cuda*' > "$out/gpu_tests.log" 2>&1
echo "gdmr_tests exit $?"
grep -E "FAILED|PASSED|SKIPPED|point rules" "$out/gpu_tests.log" | tail -20
for build in base new; do
  bin=./.devbin/bench_backends; [ "$build" = base ] && bin=./.devbin/bench_backends_base
  timeout 100 "$bin" assets/lake_superior.poly 30 0.008 --backends cuda,vulkan --mis device --cpu-max-triangles 0 \
    --cgal-max-triangles 0 --csv "$out/speed_$build.csv" > "$out/speed_$build.md" 2>&1
  echo "bench_backends $build exit $?"; cat "$out/speed_$build.md" | tail -8
done
if command -v python3 >/dev/null; then
  for b in cuda vulkan; do
    timeout 100 python3 bench/vs_triangle.py --gdmr ./.devbin/gdmr --backend "$b" --timeout 15 --jobs 4 \
      --switches=-pq30,-pq33,-pq34,-pq30a1,-pq33a1,-pq30a0.0001,-pq33a0.0001,-pq30a0.01,-pq33a0.01 \
      --csv "$out/vs_triangle_$b.csv" > "$out/vs_triangle_$b.md" 2> "$out/vs_triangle_$b.err"
    echo "vs_triangle $b exit $?"; tail -1 "$out/vs_triangle_$b.err"
  done
fi
