#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ in build-fuzz (clang, ASan + UBSan, coverage) and runs
# each for a short deterministic run from its seed corpus (fuzz/corpus/<target>, dictionary
# fuzz/<target>.dict). Exits non-zero when a target crashes, leaks, hangs or fails to build.
#
#   scripts/fuzz.sh                 every target, -seed=1 -runs=N (N per target below, ~30 s each)
#   scripts/fuzz.sh --time S        every target for S seconds instead (e.g. 600)
#   scripts/fuzz.sh --time S NAME   one target
#   QUADSIM_FUZZ_BUILD_DIR=DIR      another build folder (default ./build-fuzz)
#
# Needs clang and libclang-rt-14-dev (scripts/setup.sh installs them); installs nothing.
# The corpus folders are read only: new inputs go to a temporary folder, removed at the end;
# a crash leaves its input as build-fuzz/crash-* (libFuzzer's -artifact_prefix).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${QUADSIM_FUZZ_BUILD_DIR:-$root/build-fuzz}
time_s=""
if [[ ${1:-} == --time ]]; then time_s=$2; shift 2; fi
only=${1:-}

command -v clang >/dev/null && command -v clang++ >/dev/null ||
  { echo "fuzz.sh: clang not found (scripts/setup.sh installs it)" >&2; exit 1; }

# Runs per target for the short run: about 30 s each on this machine, deterministic (-seed=1).
declare -A runs=([fuzz_scenario]=30000 [fuzz_study]=10000 [fuzz_gains]=50000
                 [fuzz_wind_csv]=8000 [fuzz_model]=6000)
targets=(fuzz_scenario fuzz_study fuzz_gains fuzz_wind_csv fuzz_model)
[[ -n $only ]] && targets=("$only")

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DQUADSIM_BUILD_FUZZ=ON -DQUADSIM_BUILD_TESTS=OFF -DQUADSIM_BUILD_BENCH=OFF >/dev/null
nice cmake --build "$build" -j2 --target "${targets[@]}"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t"
  limit=(-runs="${runs[$t]}")
  [[ -n $time_s ]] && limit=(-max_total_time="$time_s")
  echo "fuzz.sh: $t ${limit[*]}"
  # New inputs go to $work/$t (first folder); the shipped corpus is only read.
  if ! nice "$build/fuzz/$t" -seed=1 "${limit[@]}" -timeout=10 -rss_limit_mb=2048 \
       -max_len=65536 -dict="$root/fuzz/$t.dict" -artifact_prefix="$build/" \
       -print_final_stats=1 "$work/$t" "$root/fuzz/corpus/$t" 2>"$work/$t.log"; then
    tail -n 60 "$work/$t.log" >&2
    echo "fuzz.sh: $t FAILED (input saved under $build/)" >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t.log" | tr '\n' ' '
    echo
  fi
done
exit $status
