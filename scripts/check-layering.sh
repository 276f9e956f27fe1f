#!/bin/sh
# The include rules of docs/ARCHITECTURE.md ("Layers: who may include whom"), checked on the sources: every
# #include "folder/..." in a folder must name one of the folders that folder may use. The engine's headers include
# relative to themselves ("../core/mesh.h"; scripts/check-header-includes.sh says why): such an include is read as
# the folder it reaches ("core/mesh.h"). Includes without a folder (a file's own neighbours, generated shader
# headers) are not layering and are not looked at.
# Usage: scripts/check-layering.sh [repository root]   (ctest runs it as "layering"); exit 1 on a violation.
root=${1:-$(dirname "$0")/..}
cd "$root" || exit 2

# rule FOLDER "ALLOWED..." ["EXEMPT FILE..."]: the files of FOLDER may include only from the ALLOWED folders
# (prefixes such as core/ or backends/cpu/). EXEMPT files are known exceptions, each with the reason at its rule.
rule() {
  folder=$1 allowed=$2 exempt=$3
  find "$folder" -type f \( -name '*.h' -o -name '*.cpp' -o -name '*.cu' -o -name '*.cuh' \) | sort |
    xargs grep -Hn '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[^"]*/' |
    awk -v folder="$folder" -v allowed="$allowed" -v exempt=" $exempt " '{
      split($0, part, ":")
      if (index(exempt, " " part[1] " ")) next
      inc = $0
      sub(/^[^"]*"/, "", inc)
      sub(/".*$/, "", inc)
      if (inc ~ /^\.\.\//) {  # relative to the file: resolved against its folder under src/engine
        d = part[1]
        sub(/\/[^\/]*$/, "", d)
        sub(/^src\/engine\/?/, "", d)
        while (inc ~ /^\.\.\//) {
          sub(/^\.\.\//, "", inc)
          if (d ~ /\//) sub(/\/[^\/]*$/, "", d); else d = ""
        }
        if (d != "") inc = d "/" inc
      }
      n = split(allowed, a, " ")
      for (i = 1; i <= n; ++i) if (index(inc, a[i]) == 1) next
      printf "%s:%s: includes \"%s\"; %s may include only from: %s\n", part[1], part[2], inc, folder, allowed
    }' | tee -a "$tmp"
}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT

e=src/engine
rule $e/core "core/"
rule $e/io "core/ io/"
rule $e/triangulate "core/ io/ triangulate/"
rule $e/refine "core/ refine/"
rule $e/coarsen "core/ refine/ coarsen/"
rule $e/check "core/ refine/ check/"
rule $e/backends/cpu "core/ refine/ backends/cpu/"
rule $e/backends/vulkan "core/ refine/ backends/vulkan/"
rule $e/backends/cuda "core/ refine/ backends/cuda/"
rule $e/api "core/ io/ triangulate/ refine/ coarsen/ check/ backends/ api/"
# The CLI parses arguments, prints progress and the summary and picks writers; the pipeline itself is the API's
# (api/pipeline.h, the stages gdmr::Mesher runs), so nothing here includes refine/ or triangulate/.
rule src/cli "api/ core/ io/ check/"
# The viewer uses the engine and the API (its switches: api/cli_options.h), never the CLI program's sources.
rule src/viewer "api/ core/ io/ triangulate/ refine/ coarsen/ check/ backends/vulkan/"
# The Python module uses the API, and io/ for Triangle's output conventions its triangulate() reproduces
# (boundary markers, -o2 nodes) as the CLI's writers do.
rule src/python "api/ core/ io/"
# A bare include resolves through an include path: the viewer must not reach the CLI's sources that way either.
for f in $(find src/viewer -type f \( -name '*.h' -o -name '*.cpp' \) | sort); do
  for inc in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"/]*\)".*/\1/p' "$f"); do
    if [ -f "src/cli/$inc" ] && [ ! -f "src/viewer/$inc" ]; then
      echo "$f: includes \"$inc\" from src/cli; the viewer may not use the CLI's sources" | tee -a "$tmp"
    fi
  done
done

if [ -s "$tmp" ]; then
  echo "layering: $(wc -l < "$tmp") include(s) against the rules (docs/ARCHITECTURE.md, Layers)"
  exit 1
fi
echo "layering: every include follows the rules"
