#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the example application (examples/, find_package(gdmr)) is
# configured against that prefix alone, built, run, and its output checked: the installed headers, libraries,
# exported targets and package config work for someone else's project. Also: the headers sit under one gdmr/
# prefix and the package puts only P/include on the consumer's include path (<gdmr/gdmr.h> builds, a generic
# "core/mesh.h" is not found), and the package config asks the consumer for no CGAL (nor CUDA, when gdmr was
# built without it).
#   test_install.sh <gdmr build dir> <examples dir> <cmake>
set -euo pipefail
build=$1 examples=$2 cmake=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/gdmr-install-test.XXXXXX")
trap 'rm -rf "$work"' EXIT

"$cmake" --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/gdmr include/gdmr/gdmr.h include/gdmr/api/gdmr.h include/gdmr/core/mesh.h lib/libgdmr_api.a \
         lib/libgdmr_engine.a lib/cmake/gdmr/gdmrConfig.cmake lib/cmake/gdmr/gdmrTargets.cmake; do
  [ -e "$work/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
# gdmr/gdmr.h sits beside api/ and core/, not in a gdmr/gdmr/ of its own.
[ ! -e "$work/prefix/include/gdmr/gdmr" ] || { echo "include/gdmr/gdmr/ should not exist"; exit 1; }
"$work/prefix/bin/gdmr" --version

# The exported include directory is P/include itself (not P/include/gdmr, which would bring "core/mesh.h").
targets="$work/prefix/lib/cmake/gdmr/gdmrTargets.cmake"
grep -q 'INTERFACE_INCLUDE_DIRECTORIES "${_IMPORT_PREFIX}/include"$' "$targets" ||
  { echo "gdmr's exported include directory is not P/include:"; grep INTERFACE_INCLUDE_DIRECTORIES "$targets"; exit 1; }
# Consumers need no CGAL: no CGAL target in the exported link interfaces, and configuring with CGAL disabled works
# below. Without CUDA in this build, no CUDA either.
if grep -q "CGAL::" "$work"/prefix/lib/cmake/gdmr/gdmrTargets*.cmake; then
  echo "the exported targets name CGAL"; exit 1
fi
no_cuda=()
if grep -q '^set(gdmr_HAS_CUDA OFF)$' "$work/prefix/lib/cmake/gdmr/gdmrConfig.cmake"; then
  no_cuda=(-DCMAKE_DISABLE_FIND_PACKAGE_CUDAToolkit=ON)
  if grep -q 'CUDA::' "$work"/prefix/lib/cmake/gdmr/gdmrTargets*.cmake; then
    echo "built without CUDA, yet the exported targets name CUDA"; exit 1
  fi
fi

# The example includes nothing of gdmr's but <gdmr/gdmr.h>.
if grep -h '^#include' "$examples"/*.cpp | grep gdmr | grep -vx '#include <gdmr/gdmr.h>'; then
  echo "the example includes gdmr headers other than <gdmr/gdmr.h>"; exit 1
fi
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
"$cmake" -S "$examples" -B "$work/example" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON "${no_cuda[@]}" \
  > "$work/configure.log" || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/example" > "$work/build.log" || { cat "$work/build.log"; exit 1; }

# Another project against the same package: the engine's headers under their gdmr/ prefix compile, the generic
# name "core/mesh.h" must not be found (it would shadow, or be shadowed by, the consumer's own core/mesh.h).
mkdir -p "$work/consumer"
cat > "$work/consumer/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(gdmr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gdmr REQUIRED)
add_library(prefixed OBJECT prefixed.cpp)
target_link_libraries(prefixed PRIVATE gdmr::gdmr)
add_library(generic OBJECT generic.cpp)
target_link_libraries(generic PRIVATE gdmr::gdmr)
CMAKE
printf '#include <gdmr/core/mesh.h>\n#include <gdmr/io/triangle_writer.h>\nint prefixed() { return 0; }\n' \
  > "$work/consumer/prefixed.cpp"
printf '#include "core/mesh.h"\nint generic() { return 0; }\n' > "$work/consumer/generic.cpp"
"$cmake" -S "$work/consumer" -B "$work/consumer/build" "${generator[@]}" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON "${no_cuda[@]}" > "$work/consumer.log" || { cat "$work/consumer.log"; exit 1; }
"$cmake" --build "$work/consumer/build" --target prefixed > "$work/prefixed.log" 2>&1 ||
  { cat "$work/prefixed.log"; echo "<gdmr/core/mesh.h> did not compile against the installed package"; exit 1; }
if "$cmake" --build "$work/consumer/build" --target generic > "$work/generic.log" 2>&1; then
  echo "#include \"core/mesh.h\" compiled against the installed package: generic names are on the include path"
  exit 1
fi
grep -q 'core/mesh.h' "$work/generic.log" || { cat "$work/generic.log"; echo "generic.cpp failed otherwise"; exit 1; }
echo "include path: <gdmr/...> found, \"core/mesh.h\" not"

out=$("$work/example/mesh_from_arrays" cpu)
echo "$out"
# The plate: converged, the checker content (it tests the 30-degree and area bounds), area 1 - 0.2^2.
grep -q '^stop converged: no poor triangle left$' <<< "$out"
grep -q '^check ok$' <<< "$out"
grep -q 'total area 0.96$' <<< "$out"
awk '/^quality min angle/ { ok = ($4 >= 30) } END { exit !ok }' <<< "$out" || { echo "min angle below 30"; exit 1; }
triangles=$(sed -n 's/^mesh \([0-9]*\) triangles.*/\1/p' <<< "$out")
[ "${triangles:-0}" -gt 500 ] || { echo "too few triangles: ${triangles:-none}"; exit 1; }
echo "install_and_example: ok"
