#!/bin/sh
# The viewer in a real window under Xvfb: screenshots of key.poly at iteration 0 and after 6 iterations (Vulkan
# backend) and after 6 iterations on the cpu backend, checked pixel by pixel by gdmr_viewer_png_check
# (src/viewer/test/png_check.cpp): every picture shows a mesh in the quality-ramp colours with its segments and the
# side panel; the refined picture differs from the first and its colours read back a mean smallest angle at least
# 5 degrees higher; the cpu and Vulkan pictures are the same (the backends build identical meshes).
# The refined Vulkan mesh is also checked by the engine's checker (--check: valid, Delaunay, conforming to the input).
# Run to the end on both backends, the viewer shows the coarsened mesh the CLI writes (the same counts).
# Exit 77 (skipped) without xvfb-run/Xvfb, or when the viewer finds no display or usable Vulkan device (its exit 5).
#
# usage: test_viewer.sh VIEWER CHECKER ASSETS_DIR OUT_DIR
set -u
viewer=$1 check=$2 assets=$3 out=$4
panel=380  # kPanelWidth in src/viewer/ui_panels.h: the checker looks at the view right of it

if ! command -v xvfb-run >/dev/null 2>&1 || ! command -v Xvfb >/dev/null 2>&1; then
  echo "SKIP: xvfb-run/Xvfb not installed"
  exit 77
fi
mkdir -p "$out" || exit 1
rm -f "$out"/*.png

shot() {  # shot NAME VIEWER-ARGS...
  name=$1
  shift
  xvfb-run -a -s "-screen 0 1280x800x24" "$viewer" --screenshot "$out/$name.png" "$@" -q30 "$assets/key.poly" \
    > "$out/$name.log" 2>&1
  rc=$?
  cat "$out/$name.log"
  if [ $rc -eq 5 ]; then
    echo "SKIP: the viewer found no display or no usable Vulkan device"
    exit 77
  fi
  if [ $rc -ne 0 ] || [ ! -s "$out/$name.png" ]; then
    echo "FAIL: gdmr-viewer $* exited $rc without writing $out/$name.png"
    exit 1
  fi
}

shot it0 --iterations 0
shot it6 --iterations 6 --check
shot it6_cpu --iterations 6 --backend cpu
# To the end: the last step coarsens as the CLI does (gdmr -pq30 assets/key.poly: 11 iterations, 99 triangles
# refined, 91 after the coarsening; docs/CLI.md), on either backend, and the checker passes with the bound.
shot end --iterations 50 --check
shot end_cpu --iterations 50 --backend cpu --check
for name in end end_cpu; do
  if ! grep -q "11 iterations, 91 triangles, 76 vertices" "$out/$name.log" || ! grep -q "check ok" "$out/$name.log"; then
    echo "FAIL: $name: the viewer's final mesh is not the CLI's coarsened mesh (91 triangles, 76 vertices)"
    exit 1
  fi
done

"$check" --panel $panel refines "$out/it0.png" "$out/it6.png" || exit 1
"$check" --panel $panel same "$out/it6.png" "$out/it6_cpu.png" || exit 1
echo "viewer screenshots in $out: all checks passed"
