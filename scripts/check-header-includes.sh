#!/bin/sh
# The engine's headers are installed under P/include/gdmr in their source layout, and consumers get P/include
# alone (cmake/Install.cmake): so every #include "..." in a header under src/engine must name a file relative to
# that header's own folder ("mesher.h", "../core/mesh.h"), never through the engine's include directory
# ("core/mesh.h", which the .cpp files use). A root-relative include would still build in the tree and only break
# for someone else's project; this check fails first. Angle-bracket includes (<vulkan/vulkan.h>) are not looked at.
# gdmr/gdmr.h is exempt: installed, it sits one folder up, beside api/ (see its comment).
# Usage: scripts/check-header-includes.sh [repository root]   (ctest runs it as "header_includes").
root=${1:-$(dirname "$0")/..}
cd "$root/src/engine" || exit 2

bad=0
for f in $(find . -name '*.h' ! -path ./gdmr/gdmr.h | sort); do
  dir=$(dirname "$f")
  for inc in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$f"); do
    if [ ! -f "$dir/$inc" ]; then
      echo "src/engine/${f#./}: #include \"$inc\" is not a file next to it; installed headers include each other" \
           "relative to themselves (e.g. \"../core/mesh.h\")"
      bad=$((bad + 1))
    fi
  done
done
if [ "$bad" -gt 0 ]; then
  echo "header_includes: $bad include(s) that an installed header could not resolve"
  exit 1
fi
echo "header_includes: every engine header includes its neighbours relative to itself"
