#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build-fuzz and runs each for
# the given time with the seed corpus of fuzz/corpus/. Exits non-zero if any target crashed;
# crash inputs are kept in build-fuzz/artifacts/.
# Usage: scripts/fuzz.sh [seconds per target, default 30] [target ...]
#   Default targets: the LAMMPS text parser and the two structured HDF5 fuzzers, which damage
#   valid files field by field. fuzz_snapshot_bytes and fuzz_checkpoint_bytes (raw bytes into the
#   HDF5 library's own file parser) run only when named: HDF5 1.10 is not hardened against
#   malformed files and crashes inside H5Fopen/H5Dread, outside our code (docs in fuzz/README.md).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-30}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_lammps_data fuzz_snapshot_fields fuzz_checkpoint_fields)
build=${EDWARDS_FUZZ_BUILD:-$root/build-fuzz}
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" >/dev/null || exit 2
cmake --build "$build" -j2 --target fuzz_make_corpus "${targets[@]}" || exit 2

# Seeds: the committed inputs plus the HDF5 ones written by the current code.
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds"
cp -r "$root/fuzz/corpus/." "$seeds/"
"$build/fuzz/fuzz_make_corpus" "$seeds" || exit 2

failed=0
mkdir -p "$build/artifacts"
for t in "${targets[@]}"; do
  case $t in
    fuzz_lammps_data) seed=lammps_data ;;
    fuzz_snapshot_bytes) seed=snapshot ;;
    fuzz_checkpoint_bytes) seed=checkpoint ;;
    *) seed=fields ;;
  esac
  work=$build/corpus/$t
  mkdir -p "$work"
  log=$build/$t.log
  echo "== $t: ${seconds}s, seeds fuzz/corpus/$seed"
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1} \
    "$build/fuzz/$t" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$build/artifacts/$t-" "$work" "$seeds/$seed" >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
  if [ $rc -ne 0 ]; then
    failed=1
    echo "   CRASH (exit $rc) after ${runs:-?} runs; log $log"
    grep -m3 -E 'ERROR|SUMMARY|runtime error' "$log" | sed 's/^/   /'
  else
    echo "   ok: ${runs:-?} runs, no crash"
  fi
done
exit $failed
