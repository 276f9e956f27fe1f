#!/usr/bin/env bash
# Builds the benchmarks in Release and runs them all, one process at a time (they are single-threaded and the
# timings are only meaningful without a second heavy process competing for the cores), writing bench/results/:
#   run_info.txt       commit, date, machine, compiler, load: what every number below was measured with
#   paper_table.csv/md the paper's Tables 1 and 2 (bench_paper_table)
#   vs_cgal.csv/md     gdmr serial vs CGAL on Lake Superior (bench_vs_cgal), iterations.csv its per-iteration log
#   backend_auto.txt   how long --backend auto takes to decide (bench_backend_auto)
#   meshes/*.png       refined meshes of the six domains (uncompressed; plot.py recompresses them into docs/img)
# then bench/plot.py draws docs/img/*.png.
#
#   bench/run_benchmarks.sh [--quick]     (--quick: one repeat, skips the 1M-triangle runs)
# Environment: BUILD_DIR (default build-bench), REPEAT (default 3), CGAL_LIMIT_S (default 300 CPU seconds),
# QUIET_WAIT_S (default 600): before each benchmark, wait up to this long for other processes to use less than
# half a core (on a shared 2-core machine a concurrent build slows even the CPU time of a run by ~50%).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build-bench}"
RESULTS="$ROOT/bench/results"
REPEAT="${REPEAT:-3}"
CGAL_LIMIT_S="${CGAL_LIMIT_S:-300}"
QUIET_WAIT_S="${QUIET_WAIT_S:-600}"
QUICK=0
if [ "${1:-}" = "--quick" ]; then QUICK=1; REPEAT=1; fi

cmake -S "$ROOT" -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGDMR_BUILD_BENCH=ON >/dev/null
cmake --build "$BUILD_DIR" -j2 --target bench_vs_cgal bench_paper_table bench_backend_auto
VS="$BUILD_DIR/bench/bench_vs_cgal"
PT="$BUILD_DIR/bench/bench_paper_table"

mkdir -p "$RESULTS/meshes"
rm -f "$RESULTS"/*.csv "$RESULTS"/*.md "$RESULTS"/meshes/*.png
{
  echo "commit: $(git -C "$ROOT" rev-parse HEAD)$(git -C "$ROOT" diff --quiet HEAD -- src bench || echo ' (+ uncommitted changes in src/ or bench/)')"
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "machine: $(nproc)-core $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo)"
  echo "compiler: $(c++ --version | head -1)"
  echo "cgal: $(dpkg-query -W -f='${Version}' libcgal-dev 2>/dev/null || echo unknown)"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
} > "$RESULTS/run_info.txt"
cat "$RESULTS/run_info.txt"

# Cores kept busy by everything on the machine over the next second (from /proc/stat).
busy_cores() {
  local a b
  a=($(head -1 /proc/stat)); sleep 1; b=($(head -1 /proc/stat))
  awk -v n="$(nproc)" -v ai="${a[4]}" -v bi="${b[4]}" -v at="$(( ${a[1]}+${a[2]}+${a[3]}+${a[4]}+${a[5]}+${a[6]}+${a[7]} ))" \
      -v bt="$(( ${b[1]}+${b[2]}+${b[3]}+${b[4]}+${b[5]}+${b[6]}+${b[7]} ))" \
      'BEGIN { d = bt - at; printf "%.2f", (d > 0 ? n * (1 - (bi - ai) / d) : 0) }'
}
# wait_quiet WHAT: waits (up to QUIET_WAIT_S) until the machine is nearly idle, and logs what it found.
wait_quiet() {
  local waited=0 busy
  while :; do
    busy=$(busy_cores)
    if awk -v b="$busy" 'BEGIN { exit !(b < 0.5) }' || [ $waited -ge "$QUIET_WAIT_S" ]; then break; fi
    sleep 4; waited=$((waited + 5))
  done
  echo "$1: started after waiting ${waited}s, other load $busy cores" >> "$RESULTS/run_info.txt"
}

echo "== paper tables =="
wait_quiet "paper tables"
"$PT" --csv "$RESULTS/paper_table.csv" --png-dir "$RESULTS/meshes" | tee "$RESULTS/paper_table.md"

echo "== gdmr serial vs CGAL =="
LAKE="$ROOT/assets/lake_superior.poly"
# Area bounds for gdmr giving about 250k and 1M triangles on Lake Superior (coordinates in km).
AREA_250K=0.5
AREA_1M=0.125
first=1
# vs LABEL ANGLE AREA [extra flags...]: one bench_vs_cgal row. If CGAL hits its limit at this angle (it has no
# termination guarantee above about 20.7 degrees), the same row is re-run with CGAL at the next lower angle of
# 28, 25, 22, 20.7 so the table still has a CGAL figure (the "angle gdmr / CGAL" column says which angle CGAL
# got; the limited row is kept in the CSV too).
vs() {
  local label="$1" angle="$2" area="$3"
  shift 3
  local header=()
  if [ $first = 1 ]; then header=(--header); first=0; fi
  local cgal_angle="$angle" tmp="$RESULTS/.last.csv"
  local tries=0
  for fallback in "$angle" 28 25 22 20.7; do
    tries=$((tries + 1))
    if [ $tries -gt 1 ] && awk -v f="$fallback" -v a="$angle" 'BEGIN { exit !(f >= a) }'; then continue; fi
    cgal_angle="$fallback"
    rm -f "$tmp"
    wait_quiet "$label (CGAL at $cgal_angle)"
    "$VS" --input "$LAKE" --angle "$angle" --cgal-angle "$cgal_angle" --area "$area" --repeat "$REPEAT" \
      --cgal-limit-s "$CGAL_LIMIT_S" --label "$label" --csv "$tmp" "${header[@]}" "$@" | tee -a "$RESULTS/vs_cgal.md"
    header=()
    # Keep every row, a limited one too: append without repeating the header.
    if [ -f "$RESULTS/vs_cgal.csv" ]; then tail -n +2 "$tmp" >> "$RESULTS/vs_cgal.csv"; else cp "$tmp" "$RESULTS/vs_cgal.csv"; fi
    if ! tail -1 "$tmp" | grep -q -e ',time limit,' -e ',vertex cap,'; then break; fi
    echo "(CGAL did not finish at $cgal_angle degrees; trying a lower CGAL angle)"
    rm -f "$RESULTS/iterations.csv"  # gdmr's per-iteration log is rewritten by the re-run
  done
  rm -f "$tmp"
}
vs "q30 250k, CGAL edge = equilateral" 30 $AREA_250K
vs "q30 250k, CGAL edge matched to count" 30 $AREA_250K --match-count
vs "q20.7 250k, CGAL edge = equilateral" 20.7 $AREA_250K
vs "q20.7 250k, CGAL edge matched to count" 20.7 $AREA_250K --match-count
if [ $QUICK = 0 ]; then
  vs "q30 1M, CGAL edge = equilateral" 30 $AREA_1M --iter-csv "$RESULTS/iterations.csv"
  vs "q30 1M, CGAL edge matched to count" 30 $AREA_1M --match-count
  vs "q20.7 1M, CGAL edge = equilateral" 20.7 $AREA_1M
  vs "q20.7 1M, CGAL edge matched to count" 20.7 $AREA_1M --match-count
  vs "q30 1M no shells, CGAL edge matched to count" 30 $AREA_1M --match-count --no-shells
fi
echo "== --backend auto: time to decide, and a small run with the API's defaults =="
"$BUILD_DIR/bench/bench_backend_auto" 20 | tee "$RESULTS/backend_auto.txt"
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$RESULTS/run_info.txt"

echo "== plots =="
/usr/bin/python3 "$ROOT/bench/plot.py" --results "$RESULTS" --out "$ROOT/docs/img"
