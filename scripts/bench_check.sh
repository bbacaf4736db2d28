#!/usr/bin/env bash
# The closed loop's cost against a bare mj_step, by instruction count (issue 20 item 9): runs
# one iteration each of `BM_BareMjStep/2` (bare mj_step on the model as flown, loaded like a
# flight: 20000 RK4 steps) and `BM_Flight` (the same 20 s, 1 kHz RK4 flight through RunScenario)
# of build/tests/bench_flight under `valgrind --tool=callgrind` and compares callgrind's total
# instruction counts (Ir, the whole process: start-up, model load, the 20000 steps). Instruction
# counts do not depend on the machine's load, so the check is exact where CPU times are not.
#
#   bash scripts/bench_check.sh              # about 25 s of CPU (1-2 min wall on a loaded machine)
#   QUADSIM_BUILD_DIR=DIR ...                # another build (default: ./build)
#   QUADSIM_BENCH_MAX_RATIO=1.25 ...         # the limit (default 1.25, the README's target)
#
# Prints both totals, their ratio and the difference per step; exits 1 when the flight costs
# more than QUADSIM_BENCH_MAX_RATIO times the loaded bare step, 0 otherwise. Run by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${QUADSIM_BUILD_DIR:-build}
max=${QUADSIM_BENCH_MAX_RATIO:-1.25}
bench=$build/tests/bench_flight
command -v valgrind >/dev/null 2>&1 ||
  { echo "bench_check.sh: valgrind not found (bash scripts/setup.sh installs it)" >&2; exit 1; }
if [[ ! -x $bench ]]; then
  cmake --build "$build" -j"$(nproc)" --target bench_flight >/dev/null
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# count NAME FILTER: callgrind's total Ir of one run of the benchmark FILTER (which must run
# exactly one iteration: under callgrind an iteration takes seconds, past the benchmark's
# MinTime, so Google Benchmark stops after the first; checked from its JSON output).
count() {
  local name=$1 filter=$2
  valgrind --tool=callgrind --callgrind-out-file="$work/$name.out" "$bench" \
    --benchmark_filter="$filter" --benchmark_format=json >"$work/$name.json" 2>"$work/$name.log" ||
    { cat "$work/$name.log" >&2; echo "bench_check.sh: $name failed" >&2; exit 1; }
  /usr/bin/python3 - "$work/$name.json" "$work/$name.out" "$name" <<'EOF'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
if len(runs) != 1 or runs[0]["iterations"] != 1 or runs[0].get("error_occurred"):
    sys.exit(f"bench_check.sh: {sys.argv[3]}: expected one run of one iteration, got "
             + ", ".join(f"{r['name']} x {r['iterations']}" for r in runs))
for line in open(sys.argv[2]):
    if line.startswith("totals:") or line.startswith("summary:"):
        print(line.split()[1])
        break
else:
    sys.exit(f"bench_check.sh: {sys.argv[3]}: no total in the callgrind output")
EOF
}

bare=$(count bare '^BM_BareMjStep/2')
flight=$(count flight '^BM_Flight/')
/usr/bin/python3 - "$bare" "$flight" "$max" <<'EOF'
import sys
bare, flight, limit = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
steps = 20000
ratio = flight / bare
print(f"bench_check: loaded bare mj_step (BM_BareMjStep/2) {bare / 1e6:.1f} M instructions, "
      f"flight (BM_Flight) {flight / 1e6:.1f} M: {ratio:.4f}x (limit {limit}x); "
      f"the closed loop adds {(flight - bare) / steps:.0f} instructions per step "
      f"(bare: {bare / steps:.0f} per step, start-up and model load included)", flush=True)
if ratio > limit:
    sys.exit(f"bench_check.sh: the flight costs {ratio:.4f}x the loaded bare step, more than "
             f"{limit}x: profile with valgrind --tool=callgrind and callgrind_annotate "
             "--inclusive=yes (README, Speed)")
EOF
