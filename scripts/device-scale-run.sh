#!/usr/bin/env bash
# One call on a GPU machine (at most 9 minutes: every step under `timeout`): the scale series of issue 6 with the
# device-side MIS in the GPU-resident loop (--mis device), Vulkan and CUDA, end to end, each mesh through the exact
# checker (--check-distinct: the second backend's mesh is compared bit for bit with the first's and checked only if it
# differs). In order:
#   1. Lake Superior at about 110M triangles (-a0.00115), the >= 100M run that must complete and pass the checker;
#   2. Lake Superior at about 1M, 4M, 16M and 64M triangles (-a 0.125 0.0315 0.0079 0.00197), with the serial
#      reference (same MIS rule, the same mesh) up to 16M;
#   3. the square with 50 holes at about 1M, 4M, 16M and 64M (-a 1.3e-6 3.2e-7 8e-8 2e-8), serial up to 16M;
#   4. only with GDMR_SCALE_SQUARE_LARGE=1: the square at about 108M (-a1.2e-8).
# The areas come from serial runs on the dev machine (triangles ~ 1/area: Lake Superior 125.9k/area, the square
# 1.29/area; docs/BENCHMARKS.md, "GPU-resident loop"). Results go to $OUT (or out/device): scale.csv (every row),
# scale_*.md (the tables as printed), gpu.txt. bench/plot.py draws time and triangles/s against size from scale.csv
# (copy it to bench/results/scale_<card>_run<k>.csv).
# Expects .devbin/ from scripts/make-device-bundle.sh and, where the machine has no Vulkan loader, .gl/ (as
# scripts/device-run.sh). Knobs: GDMR_SCALE_BACKENDS (default vulkan,cuda), GDMR_BATCH, GDMR_LARGE_SECONDS,
# GDMR_SERIES_SECONDS (per domain), GDMR_CPU_MAX (largest serial mesh, default 17M), GDMR_SCALE_SQUARE_LARGE.
set -uo pipefail
cd "$(dirname "$0")/.."
out="${OUT:-out/device}"
. scripts/device-env.sh  # loader, library path, driver, gpu.txt
gpus="${GDMR_SCALE_BACKENDS:-vulkan,cuda}"
common=(--mis device --batch "${GDMR_BATCH:-8}" --check-distinct --cgal-max-triangles 0 --csv "$out/scale.csv")
step() {  # step NAME SECONDS INPUT AREAS... -- bench_backends options
  local name=$1 secs=$2
  shift 2
  echo "== $name (limit ${secs} s) $(date -u +%T)"
  timeout "$secs" ./.devbin/bench_backends "$@" "${common[@]}" | tee "$out/scale_$name.md"
  echo "== $name: exit ${PIPESTATUS[0]} $(date -u +%T)"
}
free -g | head -2
step lake_110m "${GDMR_LARGE_SECONDS:-200}" assets/lake_superior.poly 30 0.00115 --backends "$gpus"
step lake_series "${GDMR_SERIES_SECONDS:-165}" assets/lake_superior.poly 30 0.125 0.0315 0.0079 0.00197 \
  --backends "$gpus,cpu" --cpu-max-triangles "${GDMR_CPU_MAX:-17000000}"
step square_series "${GDMR_SERIES_SECONDS:-165}" assets/square_holes.poly 30 1.3e-6 3.2e-7 8e-8 2e-8 \
  --backends "$gpus,cpu" --cpu-max-triangles "${GDMR_CPU_MAX:-17000000}"
if [ "${GDMR_SCALE_SQUARE_LARGE:-0}" = 1 ]; then
  step square_108m "${GDMR_LARGE_SECONDS:-200}" assets/square_holes.poly 30 1.2e-8 --backends "$gpus"
fi
