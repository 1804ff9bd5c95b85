#!/usr/bin/env bash
# The whole test suite, from a clean clone (CI runs this): packages, configure (warnings as
# errors), build, ctest; then the same code under AddressSanitizer + UndefinedBehaviorSanitizer
# (build-asan: the unit tests and the fast reliability tests); then the libFuzzer targets for a
# bounded time when clang is installed. Each phase prints its wall time. docs/reliability.md.
# Long statistical validation runs are excluded here; run them with: ctest --test-dir build -L validation
#
# Environment: EDWARDS_BUILD_DIR (default build), EDWARDS_ASAN_BUILD_DIR (build-asan),
#   EDWARDS_SANITIZE_TESTS=0 skips the sanitizer phase, EDWARDS_FUZZ_SECONDS (20 per target;
#   0 skips the fuzzers). Extra arguments go to the first ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${EDWARDS_BUILD_DIR:-$root/build}
jobs=$(nproc)
t_all=$SECONDS
phase() { echo "== test.sh: $1 took $(($SECONDS - $2)) s"; }

t=$SECONDS
"$root/scripts/build.sh" "$build" -DEDWARDS_WERROR=ON
ctest --test-dir "$build" -LE validation --output-on-failure -j "$jobs" "$@"
phase "build and suite" $t

if [ "${EDWARDS_SANITIZE_TESTS:-1}" != 0 ]; then
  t=$SECONDS
  asan=${EDWARDS_ASAN_BUILD_DIR:-$root/build-asan}
  gen=()
  command -v ninja >/dev/null && [ ! -f "$asan/Makefile" ] && gen=(-G Ninja)
  # -O1: fast enough to run, optimised little enough for exact reports; -g1: line tables, all
  # that ASan and UBSan reports need, at a fraction of the compile time of full debug info.
  cmake -S "$root" -B "$asan" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DEDWARDS_SANITIZE=ON -DEDWARDS_WERROR=ON >/dev/null
  # Only what the sanitized tests need: the unit-labelled tests, the fast reliability tests and
  # the program they run.
  reliability="test_restart|test_restart_anneal|test_health|test_bad_input"
  mapfile -t targets < <(ctest --test-dir "$asan" -N -L unit | sed -n 's/^ *Test *#[0-9]*: *//p')
  cmake --build "$asan" -j "$jobs" --target edwards "${targets[@]}" ${reliability//|/ }
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  ctest --test-dir "$asan" --output-on-failure -j "$jobs" -L unit
  ctest --test-dir "$asan" --output-on-failure -j "$jobs" -R "^(${reliability})$"
  phase "sanitizers (ASan + UBSan)" $t
fi

fuzz_seconds=${EDWARDS_FUZZ_SECONDS:-20}
if [ "$fuzz_seconds" != 0 ]; then
  if command -v clang++ >/dev/null; then
    t=$SECONDS
    "$root/scripts/fuzz.sh" "$fuzz_seconds"
    phase "fuzzers (${fuzz_seconds} s per target)" $t
  else
    echo "== test.sh: clang++ not found: fuzzers skipped (apt-get install clang)"
  fi
fi
echo "== test.sh: all passed in $(($SECONDS - t_all)) s"
