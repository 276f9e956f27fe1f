#!/usr/bin/env bash
# `pip install --no-build-isolation --no-index .` (offline, the system's setuptools) into a fresh virtual
# environment, reusing this build's CMake tree (setup.py builds only the module there), then gdmr imported from
# elsewhere and used: the pip route works for someone who never touches CMake.
#   test_pip_install.sh <python> <source dir> <build dir>
set -euo pipefail
python=$1 src=$2 build=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/gdmr-pip-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$python" -m venv --system-site-packages "$work/venv"  # numpy from the system
cd "$src"
GDMR_CMAKE_BUILD_DIR="$build" "$work/venv/bin/pip" install --no-build-isolation --no-index . > "$work/pip.log" 2>&1 ||
  { cat "$work/pip.log"; exit 1; }
cd "$work"
"$work/venv/bin/python" - <<'PY'
import gdmr
import numpy as np
assert gdmr.__file__.startswith(__import__("sys").prefix), gdmr.__file__  # the installed copy, not the build's
t = gdmr.triangulate({"vertices": np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)}, "q30a0.01")
assert t["triangles"].dtype == np.int32 and len(t["triangles"]) > 100, t["triangles"].shape
print("pip_install: ok,", len(t["triangles"]), "triangles from", gdmr.__file__)
PY
