#!/usr/bin/env bash
# Regenerates every shipped study result (apps/studies/results/, and the README's study figures
# media/rates_*.png) at HEAD with the documented commands, or checks that they are not stale
# (issue 20 item 6):
#
#   bash scripts/reproduce.sh                 # regenerate every file (writes them; see the
#                                             # measured time in README.md, "Reproducing")
#   bash scripts/reproduce.sh --check         # regenerate into a temporary folder and compare
#                                             # with the shipped files (exit 1 when any differs)
#   bash scripts/reproduce.sh --cheap [--check]   # only the cheap ones (CI: .ci/run)
#   bash scripts/reproduce.sh --only NAME [--check]   # one job (names: --list)
#   bash scripts/reproduce.sh --list          # the jobs, their commands and files
#   bash scripts/reproduce.sh --readme        # print the README's study tables from the
#                                             # shipped results (what README.md must show)
#   bash scripts/reproduce.sh --speed         # re-measure the README's speed table (bench
#                                             # binaries, with the load they ran under)
#   QUADSIM_BUILD_DIR=DIR ...                 # another build (default: ./build)
#
# Every job is one quadsim command, exactly as README.md and apps/studies/README.md document it,
# run from the repository root with --threads 2 (results do not depend on the thread count). In
# write mode the tunes run first, so the studies that fly tuned gains fly the new ones; in
# --check mode every job flies the shipped inputs, so each file is checked against its own
# command. Compared: every text file byte for byte (no file under results/ holds a wall-clock
# value); figures (.png) are regenerated but not compared. The README's study tables are checked
# too (--check and --cheap --check, without --only: the tables --readme prints from the shipped
# results and six short thesis runs must appear in README.md verbatim; a few seconds).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${QUADSIM_BUILD_DIR:-$root/build}
q=$build/apps/quadsim
py=/usr/bin/python3
res=apps/studies/results

check=0 cheap=0 only="" list=0 readme=0 speed=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --check) check=1 ;;
    --cheap) cheap=1 ;;
    --only) only=$2; shift ;;
    --list) list=1 ;;
    --readme) readme=1 ;;
    --speed) speed=1 ;;
    *) echo "reproduce.sh: unknown option $1 (see the header of scripts/reproduce.sh)" >&2; exit 2 ;;
  esac
  shift
done

# The jobs: NAME|cheap or full|command (after `quadsim`)|produced=shipped ... (produced relative
# to the job's --out folder, shipped relative to the repository). Order matters in write mode.
jobs=(
  "tune_bsmc_ideal|full|tune apps/studies/tune_bsmc_ideal.yaml|gains.yaml=$res/bsmc_ideal.gains.yaml convergence.csv=$res/bsmc_ideal_convergence.csv convergence.png=$res/bsmc_ideal_convergence.png"
  "tune_smc_ideal|full|tune apps/studies/tune_smc_ideal.yaml|gains.yaml=$res/smc_ideal.gains.yaml"
  "tune_bsc_ideal|full|tune apps/studies/tune_bsc_ideal.yaml|gains.yaml=$res/bsc_ideal.gains.yaml"
  "tune_bsmc_bldc|full|tune apps/studies/tune_bsmc_bldc.yaml|gains.yaml=$res/bsmc_bldc.gains.yaml convergence.csv=$res/bsmc_bldc_convergence.csv"
  "tune_rates_bsmc|full|tune apps/studies/rates/tune_bsmc_bldc.yaml|gains.yaml=$res/rates/bsmc_bldc.gains.yaml convergence.csv=$res/rates/bsmc_bldc_convergence.csv"
  "tune_rates_smc|full|tune apps/studies/rates/tune_smc_bldc.yaml|gains.yaml=$res/rates/smc_bldc.gains.yaml convergence.csv=$res/rates/smc_bldc_convergence.csv"
  "tune_rates_bsc|full|tune apps/studies/rates/tune_bsc_bldc.yaml|gains.yaml=$res/rates/bsc_bldc.gains.yaml convergence.csv=$res/rates/bsc_bldc_convergence.csv"
  "compare|cheap|compare|compare.csv=$res/compare.csv compare.md=$res/compare.md"
  "compare_tuned|cheap|compare --gains-bsmc $res/bsmc_ideal.gains.yaml --gains-smc $res/smc_ideal.gains.yaml --gains-bsc $res/bsc_ideal.gains.yaml|compare.csv=$res/compare_tuned.csv compare.md=$res/compare_tuned.md"
  "compare_bldc|cheap|compare --actuation bldc --gains-bsmc $res/bsmc_bldc.gains.yaml|compare.csv=$res/compare_bldc.csv compare.md=$res/compare_bldc.md"
  "mass|cheap|sweep apps/studies/mass.yaml|runs.csv=$res/mass_runs.csv"
  "wind|cheap|sweep apps/studies/wind.yaml|runs.csv=$res/wind_runs.csv"
  "wind_mass|cheap|sweep apps/studies/wind_mass.yaml|runs.csv=$res/wind_mass_runs.csv"
  "montecarlo_mismatch|cheap|sweep apps/studies/montecarlo_mismatch.yaml|montecarlo.csv=$res/montecarlo_mismatch.csv montecarlo.md=$res/montecarlo_mismatch.md runs.csv=$res/montecarlo_mismatch_runs.csv"
  "envelope|full|sweep apps/studies/envelope.yaml|envelope.csv=$res/envelope.csv envelope.md=$res/envelope.md"
  "envelope_tuned|full|sweep apps/studies/envelope_tuned.yaml|envelope.csv=$res/envelope_tuned.csv envelope.md=$res/envelope_tuned.md"
  "envelope_tuned_min0.5|full|sweep apps/studies/envelope_tuned.yaml --set envelope.min=0.5|envelope.md=$res/envelope_tuned_min0.5.md"
  "rates|full|sweep apps/studies/rates/rates.yaml|runs.csv=$res/rates/rates_runs.csv by_control_rate_controller-BSMC_sensors-perfect_attitude.png=media/rates_bsmc_attitude.png by_control_rate_controller-BSMC_hand-set_sensors-mocap_imu_position.png=media/rates_bsmc_handset_mocap_position.png"
  "rates_montecarlo|full|sweep apps/studies/rates/montecarlo.yaml|montecarlo.csv=$res/rates/montecarlo.csv montecarlo.md=$res/rates/montecarlo.md runs.csv=$res/rates/montecarlo_runs.csv"
  # issue 22 item 5: the rates study on raw sensors through the EKF (its true-state row and the
  # super-twisting library law are the same file with --set, see its header)
  "rates_estimators|full|sweep apps/studies/rates/estimators.yaml|montecarlo.csv=$res/rates/estimators.csv montecarlo.md=$res/rates/estimators.md runs.csv=$res/rates/estimators_runs.csv"
  "rates_estimators_truth|cheap|sweep apps/studies/rates/estimators.yaml --set grid.sensors=[perfect] --set set.sensors=perfect --set set.estimator=truth --set montecarlo.samples=1|montecarlo.csv=$res/rates/estimators_truth.csv runs.csv=$res/rates/estimators_truth_runs.csv"
  "rates_estimators_sta|full|sweep apps/studies/rates/estimators.yaml --set grid.controller=~ --set set.controller.plugin=$build/apps/laws/super_twisting/libquadsim_sta.so --set set.switching=~|montecarlo.csv=$res/rates/estimators_sta.csv montecarlo.md=$res/rates/estimators_sta.md runs.csv=$res/rates/estimators_sta_runs.csv"
  "rates_estimators_sta_truth|cheap|sweep apps/studies/rates/estimators.yaml --set grid.controller=~ --set set.controller.plugin=$build/apps/laws/super_twisting/libquadsim_sta.so --set set.switching=~ --set grid.sensors=[perfect] --set set.sensors=perfect --set set.estimator=truth --set montecarlo.samples=1|montecarlo.csv=$res/rates/estimators_sta_truth.csv runs.csv=$res/rates/estimators_sta_truth_runs.csv"
)

if [[ $list == 1 ]]; then
  for j in "${jobs[@]}"; do
    IFS='|' read -r name kind cmd files <<<"$j"
    printf '%-22s %-5s quadsim %s\n%28s-> %s\n' "$name" "$kind" "$cmd" "" "$files"
  done
  exit 0
fi

# The README's study tables, printed from the shipped results (the single source of them),
# and the quadsim column of the thesis table from the runs it names (README, "The thesis's
# chapter 5, reproduced"), flown here into $1.
thesis_runs=(
  "setpoint|apps/scenarios/setpoint.yaml"
  "circle|apps/scenarios/circle.yaml"
  "eight|apps/scenarios/eight.yaml"
  "gust1|apps/scenarios/wind.yaml --set wind.omega=0.05 --set wind.amplitude=[0.5,1.5,3.5]"
  "gust2|apps/scenarios/wind.yaml --set wind.omega=0.05 --set wind.amplitude=[1,2,4]"
  "gust3|apps/scenarios/wind.yaml --set wind.omega=0.05"
)
readme_tables() {
  local runs=$1
  [[ -x $q ]] || { echo "reproduce.sh: $q not found (build first)" >&2; exit 1; }
  for r in "${thesis_runs[@]}"; do
    IFS='|' read -r name args <<<"$r"
    # shellcheck disable=SC2086
    "$q" run $args --no-video --set figures.enabled=false --out "$runs/$name" >/dev/null 2>&1 ||
      { echo "reproduce.sh: quadsim run $args failed" >&2; exit 1; }
  done
  "$py" scripts/reproduce_tables.py "$res" "$runs"
}

if [[ $readme == 1 ]]; then
  tmp=$(mktemp -d)
  readme_tables "$tmp"
  rm -rf "$tmp"
  exit 0
fi

if [[ $speed == 1 ]]; then
  for b in bench_flight bench_plugin; do
    [[ -x $build/tests/$b ]] || { echo "reproduce.sh: $build/tests/$b not found (build first)" >&2; exit 1; }
  done
  echo "# speed, $(date -u '+%Y-%m-%d %H:%M UTC'), load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  "$build/tests/bench_flight" --benchmark_counters_tabular=true 2>/dev/null
  "$build/tests/bench_plugin" --benchmark_counters_tabular=true 2>/dev/null
  echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
  bash scripts/bench_check.sh
  exit 0
fi

[[ -x $q ]] || { echo "reproduce.sh: $q not found (build first)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
stale=0 ran=0
t_all=$SECONDS
for j in "${jobs[@]}"; do
  IFS='|' read -r name kind cmd files <<<"$j"
  [[ -n $only && $name != "$only" ]] && continue
  [[ -z $only && $cheap == 1 && $kind != cheap ]] && continue
  ran=$((ran + 1))
  out=$work/$name
  t0=$SECONDS
  # shellcheck disable=SC2086  # the command is a word list by design
  if ! "$q" $cmd --out "$out" --threads 2 --quiet >"$work/$name.log" 2>&1; then
    cat "$work/$name.log" >&2
    echo "reproduce.sh: $name: quadsim $cmd failed" >&2
    exit 1
  fi
  for f in $files; do
    src=$out/${f%%=*} dst=${f#*=}
    [[ -f $src ]] || { echo "reproduce.sh: $name: quadsim $cmd wrote no ${f%%=*}" >&2; exit 1; }
    if [[ $check == 1 ]]; then
      [[ $dst == *.png ]] && continue
      if ! cmp -s "$src" "$dst"; then
        echo "STALE $dst (quadsim $cmd):"
        diff -u "$dst" "$src" | head -20 || true
        stale=$((stale + 1))
      fi
    else
      cp "$src" "$dst"
    fi
  done
  echo "reproduce: $name ($kind): quadsim $cmd: $((SECONDS - t0)) s"
done
[[ -n $only && $ran == 0 ]] && { echo "reproduce.sh: no job named '$only' (--list)" >&2; exit 2; }

if [[ $check == 1 && -z $only ]]; then
  # the README's study tables must be the ones the shipped results give
  mkdir -p "$work/thesis_runs"
  readme_tables "$work/thesis_runs" >"$work/tables.md"
  "$py" - "$work/tables.md" README.md <<'EOF' || stale=$((stale + 1))
import sys
readme = open(sys.argv[2], encoding="utf-8").read()
lines = open(sys.argv[1], encoding="utf-8").read().splitlines()
# table rows must appear verbatim; "cell: TEXT" lines (the thesis table's quadsim column) as text
missing = [l for l in lines if l.startswith("|") and l not in readme]
missing += [l for l in lines if l.startswith("cell: ") and "| " + l[6:] + " |" not in readme]
for l in missing:
    print("STALE README.md (bash scripts/reproduce.sh --readme prints it):", l)
sys.exit(1 if missing else 0)
EOF
fi
echo "reproduce: $ran jobs in $((SECONDS - t_all)) s, load $(cut -d' ' -f1-3 /proc/loadavg)"
if [[ $check == 1 ]]; then
  if [[ $stale -gt 0 ]]; then
    echo "reproduce.sh: $stale stale (regenerate: bash scripts/reproduce.sh$([[ $cheap == 1 ]] && echo ' --cheap'))" >&2
    exit 1
  fi
  echo "reproduce: every checked file is up to date"
fi
