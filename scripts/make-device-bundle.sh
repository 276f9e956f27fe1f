#!/usr/bin/env bash
# Packs what a GPU machine needs to run gdmr's GPU tests and benchmarks into .devbin/ (git-ignored via
# .git/info/exclude): the test binary, the CLI, bench_backends, bench_paper_table and the shared libraries a bare
# machine may lack.
# Build first (cmake --build build). The Vulkan loader comes separately (.gl/, see the device tool's notes).
# Then, on the GPU machine, from the repository root:  scripts/device-run.sh
#
# An argument names another destination folder instead of .devbin/ (its libraries go into DEST/lib, as here):
# a helper working in its own worktree bundles into a folder of the checkout the device copies, e.g.
#   scripts/make-device-bundle.sh /work/main/.dev17/new
# (that folder must be ignored there, and carried by the device call).
set -euo pipefail
cd "$(dirname "$0")/.."
dest="${1:-.devbin}"
rm -rf "$dest" && mkdir -p "$dest/lib"
for bin in tests/gdmr_tests src/cli/gdmr bench/bench_backends bench/bench_paper_table bench/bench_vk_memory; do
  if [ -f "build/$bin" ]; then cp "build/$bin" "$dest/" && strip "$dest/$(basename "$bin")"; else echo "not built: build/$bin"; fi
done
for lib in libgmp.so.10 libmpfr.so.6; do cp -L "/lib/x86_64-linux-gnu/$lib" "$dest/lib/"; done
# The tests find assets/ and tests/data/ through the source path compiled in: remember it for device-run.sh.
sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' build/CMakeCache.txt > "$dest/source_dir"
if [ "$dest" = .devbin ]; then
  exclude="$(git rev-parse --git-common-dir)/info/exclude"
  grep -qx '/.devbin/' "$exclude" 2>/dev/null || echo '/.devbin/' >> "$exclude"
fi
du -sh "$dest"
