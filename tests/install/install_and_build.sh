#!/usr/bin/env bash
# Installs the built toolkit into WORK/prefix, checks what a user finds there (CMake package,
# pkg-config file, headers, libraries, the program), then builds and runs examples/downstream
# against it with find_package(edwards).
# Usage: install_and_build.sh BUILD_DIR WORK_DIR SOURCE_DIR CXX_COMPILER CXX_LAUNCHER GENERATOR
set -euo pipefail
build=$1 work=$2 root=$3 cxx=$4 launcher=$5 generator=$6
prefix=$work/prefix
rm -rf "$work"
mkdir -p "$work/run"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"

fail() { echo "install_and_build: $*" >&2; exit 1; }
libdir=$(cd "$prefix" && ls -d lib*/cmake/edwards | head -1 | sed 's,/cmake/edwards,,')
[ -n "$libdir" ] || fail "no lib*/cmake/edwards under $prefix"
for f in "$libdir/cmake/edwards/edwardsConfig.cmake" "$libdir/cmake/edwards/edwardsConfigVersion.cmake" \
  "$libdir/cmake/edwards/edwardsTargets.cmake" "$libdir/pkgconfig/edwards.pc" "$libdir/libedwards_core.a" \
  "$libdir/libedwards_protocols.a" include/edwards/core/version.hpp include/edwards/observables/observable.hpp \
  include/edwards/protocols/packing.hpp bin/edwards; do
  [ -e "$prefix/$f" ] || fail "$prefix/$f was not installed"
done
for m in core geometry contact forces dynamics observables ensembles analysis io protocols; do
  grep -q "add_library(edwards::$m " "$prefix/$libdir/cmake/edwards/edwardsTargets.cmake" ||
    fail "edwardsTargets.cmake does not define edwards::$m"
done
# Nothing of the build or source tree may leak into the installed interface.
if grep -q -e "$build" -e "$root/modules" "$prefix/$libdir/cmake/edwards/"*.cmake; then
  fail "the installed CMake files name the build or source tree"
fi
"$prefix/bin/edwards" --version > /dev/null || fail "the installed edwards does not run"
if command -v pkg-config > /dev/null; then
  flags=$(PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig" pkg-config --cflags --libs edwards) ||
    fail "pkg-config cannot resolve edwards.pc"
  # edwards.pc finds its prefix from where it lies (pcfiledir): its -I and -L must be the prefix's.
  inc=$(PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig" pkg-config --variable=includedir edwards)
  lib=$(PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig" pkg-config --variable=libdir edwards)
  [ "$(realpath "$inc")" = "$(realpath "$prefix/include")" ] && [ -e "$lib/libedwards_core.a" ] &&
    [[ "$flags" == *-ledwards_protocols*-ledwards_core* ]] || fail "pkg-config: includedir $inc, libdir $lib, flags $flags"
fi

launch=()
[ -n "$launcher" ] && launch=(-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher")
cmake -S "$root/examples/downstream" -B "$work/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" "${launch[@]}" -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" ||
  { cat "$work/configure.log"; fail "configuring examples/downstream against $prefix failed"; }
cmake --build "$work/build" -j2 > "$work/build.log" 2>&1 ||
  { cat "$work/build.log"; fail "building examples/downstream failed"; }
cd "$work/run"
"$work/build/overdamped_shear"
[ -s overdamped_shear.h5 ] || fail "the downstream program wrote no HDF5 file"
echo "install_and_build: installed to $prefix, examples/downstream built and ran against it"
