#!/usr/bin/env bash
# Memory, start-up and end-to-end benchmark of the quadsim command (issue 10), as ratios to
# baselines measured in the same run (whole processes, GNU time's wall clock and peak RSS):
#
#   bash scripts/bench_lean.sh            # about 1 minute after the build
#   bash scripts/bench_lean.sh --long     # also a one-hour flight (about 1.5 minutes more, 3 GB of disk)
#   QUADSIM_BUILD_DIR=DIR ...             # another build (default: ./build)
#
# 1. Peak RSS of a headless circle run (--no-video, figures off) against its duration: 0.1 s
#    (the baseline), 20 s, 200 s (and 3600 s with --long); and of a 200 s run with figures.
#    Wall clock and peak RSS per process come from wait4 (what GNU time -v reports).
#    Constant memory means ratios near 1.
# 2. Start-up, median of 11 runs: `quadsim --help` and a 0.1 s headless flight, against the
#    start of /bin/true (the floor of any process on this machine).
# 3. End to end of `quadsim run circle.yaml` over 20 s, median of 5: figures off (1 kHz log,
#    and a 100 Hz log), figures on, against the flight's own time (RunScenario's wall time in
#    metrics.json of a run logging one row per second).
# Timings on a shared machine vary; the ratios and the medians are what to quote (the script
# prints `uptime`'s load with them). No pass/fail: it reports.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${QUADSIM_BUILD_DIR:-build}
q=$build/apps/quadsim
[[ -x $q ]] || { echo "bench_lean.sh: $q not found (build first)" >&2; exit 1; }
long=0
[[ ${1:-} == --long ]] && long=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
circle=apps/scenarios/circle.yaml

# timed OUT CMD...: appends "wall_s peak_kB" of one run to OUT (the wall clock to the
# microsecond, the peak RSS of that process from wait4, as GNU time reports it).
timed() {
  local out=$1; shift
  "$py" -c 'import os, subprocess, sys, time
t0 = time.perf_counter()
p = subprocess.Popen(sys.argv[2:], stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                     stderr=subprocess.DEVNULL)
_, status, ru = os.wait4(p.pid, 0)
t = time.perf_counter() - t0
if os.waitstatus_to_exitcode(status) != 0: sys.exit("bench_lean.sh: failed: " + " ".join(sys.argv[2:]))
open(sys.argv[1], "a").write(f"{t:.6f} {ru.ru_maxrss}\n")' "$out" "$@"
}
median() {  # median FILE COLUMN (1 = wall, 2 = peak kB)
  "$py" -c 'import sys, statistics as s
v = [float(l.split()[int(sys.argv[2]) - 1]) for l in open(sys.argv[1]) if l.strip()]
print(s.median(v))' "$1" "$2"
}
run() {  # run NAME DURATION [ARGS...]: a headless circle run into $work/NAME
  local name=$1 d=$2; shift 2
  "$q" run "$circle" --no-video --quiet --out "$work/$name" --set "duration=$d" "$@"
}

echo "quadsim bench_lean: $(nproc) cores, load: $(uptime | sed 's/.*load average: //')"
echo
echo "1. peak RSS of a headless circle run against its duration (ratio to the 0.1 s run)"
durations=(0.1 20 200)
(( long )) && durations+=(3600)
base_kb=
for d in "${durations[@]}"; do
  : > "$work/rss.t"
  timed "$work/rss.t" "$q" run "$circle" --no-video --quiet --out "$work/rss_$d" \
      --set "duration=$d" --set figures.enabled=false
  kb=$(median "$work/rss.t" 2)
  [[ -n $base_kb ]] || base_kb=$kb
  csv=$(stat -c %s "$work/rss_$d/timeseries.csv")
  rm -rf "$work/rss_$d"
  "$py" -c 'import sys; d, kb, base, csv = sys.argv[1:]
print(f"   {float(d):7.1f} s flight: {float(kb)/1024:6.1f} MB  ({float(kb)/float(base):.2f}x)   timeseries.csv {int(csv)/1e6:8.1f} MB")' \
      "$d" "$kb" "$base_kb" "$csv"
done
: > "$work/rss.t"
timed "$work/rss.t" "$q" run "$circle" --no-video --quiet --out "$work/rss_fig" --set duration=200
kb=$(median "$work/rss.t" 2)
"$py" -c 'import sys; kb, base = map(float, sys.argv[1:])
print(f"     200.0 s with figures: {kb/1024:5.1f} MB  ({kb/base:.2f}x; gnuplot is a child, not counted)")' "$kb" "$base_kb"

echo
echo "2. start-up, median of 11 (ratio to /bin/true)"
: > "$work/true.t"; : > "$work/help.t"; : > "$work/short.t"
for i in $(seq 11); do
  timed "$work/true.t" /bin/true
  timed "$work/help.t" "$q" --help
  timed "$work/short.t" "$q" run "$circle" --no-video --quiet --out "$work/short" \
      --set duration=0.1 --set figures.enabled=false
done
t_true=$(median "$work/true.t" 1)
"$py" -c 'import sys; t0, th, ts, mh, ms = map(float, sys.argv[1:])
print(f"   /bin/true              {t0*1e3:6.1f} ms")
print(f"   quadsim --help         {th*1e3:6.1f} ms  ({th/t0:.1f}x)  peak {mh/1024:.1f} MB")
print(f"   0.1 s headless flight  {ts*1e3:6.1f} ms  ({ts/t0:.1f}x)  peak {ms/1024:.1f} MB")' \
    "$t_true" "$(median "$work/help.t" 1)" "$(median "$work/short.t" 1)" \
    "$(median "$work/help.t" 2)" "$(median "$work/short.t" 2)"

echo
echo "3. end to end of a 20 s circle, median of 5 (ratio to the flight's own time)"
: > "$work/own.t"; : > "$work/off.t"; : > "$work/off100.t"; : > "$work/on.t"
for i in $(seq 5); do
  run own 20 --set figures.enabled=false --set log.rate=1
  "$py" -c 'import json, sys; print(json.load(open(sys.argv[1]))["wall_time"], 0)' \
      "$work/own/metrics.json" >> "$work/own.t"
  timed "$work/off.t" "$q" run "$circle" --no-video --quiet --out "$work/off" \
      --set duration=20 --set figures.enabled=false
  timed "$work/off100.t" "$q" run "$circle" --no-video --quiet --out "$work/off100" \
      --set duration=20 --set figures.enabled=false --set log.rate=100
  timed "$work/on.t" "$q" run "$circle" --no-video --quiet --out "$work/on" --set duration=20
done
"$py" -c 'import sys; own, off, off100, on = map(float, sys.argv[1:])
print(f"   the flight itself (RunScenario)     {own:6.3f} s")
print(f"   figures off, 1 kHz log (20001 rows) {off:6.3f} s  ({off/own:.2f}x)")
print(f"   figures off, 100 Hz log             {off100:6.3f} s  ({off100/own:.2f}x)")
print(f"   figures on, 1 kHz log               {on:6.3f} s  ({on/own:.2f}x)")' \
    "$(median "$work/own.t" 1)" "$(median "$work/off.t" 1)" "$(median "$work/off100.t" 1)" \
    "$(median "$work/on.t" 1)"
echo
echo "load after: $(uptime | sed 's/.*load average: //')"
