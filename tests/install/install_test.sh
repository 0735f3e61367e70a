#!/usr/bin/env bash
# The installed library as another project sees it (docs/install.md):
# 1. the engine alone (-DGOUGE_WITH_CONTINUUM=OFF -DGOUGE_WITH_COUPLING=OFF) configures
#    and builds with deal.II and Ceres made unfindable, and installs;
# 2. examples/downstream builds against that installation and runs its cell;
# 3. the full build's installation gives every component to find_package, and a program
#    linking all of them builds; an unknown component is refused by name.
# Usage: install_test.sh SOURCE_DIR FULL_BUILD_DIR WORK_DIR
set -euo pipefail
source_dir=$1 full_build=$2 work=$3
mkdir -p "$work"
jobs=$(nproc)

echo "== 1. the engine alone, without deal.II or Ceres"
cmake -S "$source_dir" -B "$work/engine" -DCMAKE_BUILD_TYPE=Release \
  -DGOUGE_WITH_CONTINUUM=OFF -DGOUGE_WITH_COUPLING=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_deal.II=ON -DCMAKE_DISABLE_FIND_PACKAGE_Ceres=ON \
  -DGOUGE_WITH_TESTS=OFF -DGOUGE_WITH_BENCHMARKS=OFF -DGOUGE_NATIVE=OFF \
  -DCMAKE_INSTALL_PREFIX="$work/engine-prefix" > "$work/engine.configure.log"
grep -q "GOUGE_WITH_DEALII = OFF" "$work/engine.configure.log"
if grep -E '^(Ceres|deal\.II)_DIR:' "$work/engine/CMakeCache.txt" | grep -v NOTFOUND; then
  echo "the engine-alone build found deal.II or Ceres"; exit 1
fi
cmake --build "$work/engine" -j"$jobs" > "$work/engine.build.log"
rm -rf "$work/engine-prefix"
cmake --install "$work/engine" > "$work/engine.install.log"
for component in io dem homogenization continuum_core; do
  test -f "$work/engine-prefix/lib/cmake/Gouge/Gouge_${component}Targets.cmake"
done
for absent in continuum coupling; do
  test ! -e "$work/engine-prefix/lib/cmake/Gouge/Gouge_${absent}Targets.cmake"
done

echo "== 2. examples/downstream against it"
rm -rf "$work/downstream"
cmake -S "$source_dir/examples/downstream" -B "$work/downstream" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/engine-prefix" > "$work/downstream.configure.log"
cmake --build "$work/downstream" -j"$jobs" > "$work/downstream.build.log"
"$work/downstream/gouge_downstream" "$work/downstream-output"
test -f "$work/downstream-output/run.h5"

echo "== 3. every component of the full build"
rm -rf "$work/full-prefix" "$work/all"
cmake --install "$full_build" --prefix "$work/full-prefix" > "$work/full.install.log"
"$work/full-prefix/bin/gouge" --version | grep -q "^gouge [0-9]"
# The installed Python reader opens the downstream example's run.
PYTHONPATH="$work/full-prefix/share/gouge/python" /usr/bin/python3 -c \
  'import sys, gouge; r = gouge.read_run(sys.argv[1]); assert r.attrs["gouge_version"]' \
  "$work/downstream-output/run.h5"
mkdir -p "$work/all-src"
cat > "$work/all-src/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.25)
project(gouge_all LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Gouge 0.2 REQUIRED COMPONENTS dem homogenization continuum_core continuum coupling)
add_executable(gouge_all main.cpp)
target_link_libraries(gouge_all PRIVATE Gouge::dem Gouge::homogenization Gouge::continuum_core Gouge::continuum
                      Gouge::coupling)
CMAKE
cat > "$work/all-src/main.cpp" <<'CPP'
#include <cstdio>
#include "io/version.hpp"
int main() { std::printf("gouge %s\n", gouge::version); }
CPP
cmake -S "$work/all-src" -B "$work/all" -DCMAKE_PREFIX_PATH="$work/full-prefix" > "$work/all.configure.log"
cmake --build "$work/all" > "$work/all.build.log"
"$work/all/gouge_all"

echo "== an unknown component is refused by name"
sed -i 's/COMPONENTS dem homogenization/COMPONENTS dem hydrodynamics/' "$work/all-src/CMakeLists.txt"
if cmake -S "$work/all-src" -B "$work/unknown" -DCMAKE_PREFIX_PATH="$work/full-prefix" > "$work/unknown.log" 2>&1; then
  echo "an unknown component was accepted"; exit 1
fi
grep -q "no component 'hydrodynamics'" "$work/unknown.log"
echo "install test: ok"
