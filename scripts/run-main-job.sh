#!/usr/bin/env bash
# The main job, from a fresh clone to a finished mesh in out/:
#   1. installs the build dependencies (scripts/install-deps.sh; needs root or sudo when something is missing),
#   2. configures and builds gdmr (Release, Ninja, into build/), everything the tests need included,
#   3. meshes the bundled Lake Superior with a 30 degree angle bound and a 0.08 km^2 area bound, checks the result,
#      and writes the mesh (Triangle files), a picture and the run's statistics.
# Safe to run again: the build is incremental and the outputs are overwritten.
# GDMR_JOBS sets the build's parallelism (default: the number of cores).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${GDMR_JOBS:-$(nproc)}"

mkdir -p out
# The Vulkan compute backend, on whatever Vulkan device the machine has (lavapipe on a machine without a GPU);
# --backend cpu is the serial reference. See docs/CLI.md for the backends.
build/src/cli/gdmr -pq30a0.08 --backend vulkan --check \
  --output out/lake_superior.1 --png out/lake_superior.png --stats out/lake_superior.json \
  assets/lake_superior.poly

echo
echo "mesh:    out/lake_superior.1.node out/lake_superior.1.ele out/lake_superior.1.poly"
echo "picture: out/lake_superior.png"
echo "stats:   out/lake_superior.json"
