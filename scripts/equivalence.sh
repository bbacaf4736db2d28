#!/usr/bin/env bash
# Behaviour-preservation check for refactors: flies every shipped scenario and the shipped
# studies, and compares the SHA-256 of their outputs with tests/equivalence.sha256.
#
#   scripts/equivalence.sh            check (exit 0 when every output is byte-identical, 1 if not)
#   scripts/equivalence.sh --update   re-record tests/equivalence.sha256 (after an intended
#                                     change of behaviour; say which and why in the commit)
#   QUADSIM_BUILD_DIR=DIR ...         use another build (default: ./build)
#
# What is compared, per shipped scenario (apps/scenarios/*.yaml, headless, no figures):
# timeseries.csv, and metrics.json with the wall-clock fields (wall_time, setup_time,
# real_time_factor) removed. Per study: sweep runs.csv (mass.yaml on MuJoCo and on the analytic
# plant, wind.yaml), envelope.csv, compare.csv, and the gains.yaml of a short seeded tune.
# Takes about 1 minute on 2 cores after the build.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${QUADSIM_BUILD_DIR:-$root/build}
quadsim=$build/apps/quadsim
[[ -x $quadsim ]] || { echo "equivalence.sh: $quadsim not found (build first)" >&2; exit 1; }
ref=$root/tests/equivalence.sha256
update=0
[[ ${1:-} == --update ]] && update=1

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3

# metrics.json without the wall-clock fields, keys in file order, as canonical JSON.
strip_wall() {
  "$py" - "$1" <<'PY'
import json, sys
p = sys.argv[1]
with open(p) as f:
    j = json.load(f)
for k in ("wall_time", "setup_time", "real_time_factor"):
    j.pop(k, None)
with open(p, "w") as f:
    json.dump(j, f, indent=1)
PY
}

for s in apps/scenarios/*.yaml; do
  n=$(basename "$s" .yaml)
  "$quadsim" run "$s" --out "$work/run/$n" --no-video --quiet --set figures.enabled=false
  strip_wall "$work/run/$n/metrics.json"
done

study() {  # study NAME COMMAND ARGS...
  local n=$1; shift
  "$quadsim" "$@" --out "$work/study/$n" --threads 2 --quiet >/dev/null
}
study mass sweep apps/studies/mass.yaml --set figures=false
study mass_analytic sweep apps/studies/mass.yaml --set figures=false --set plant=analytic
study wind sweep apps/studies/wind.yaml --set figures=false
study envelope sweep apps/studies/envelope.yaml
study compare compare
study tune tune apps/studies/tune_bsmc_ideal.yaml --set pso.swarm=6 --set pso.iterations=4

# The outputs echo absolute paths of the shipped files (metrics.json names the default model,
# compare.csv the gains files); they are written relative to the build's source tree, as <src>/,
# so any checkout or clone of the same code hashes alike.
src=$(sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' "$build/CMakeCache.txt")
[[ -n $src ]] || { echo "equivalence.sh: no source dir in $build/CMakeCache.txt" >&2; exit 1; }
find "$work/run" "$work/study" -type f \( -name '*.csv' -o -name '*.json' -o -name '*.yaml' \) \
  -exec sed -i "s|$src/|<src>/|g" {} +

{
  (cd "$work/run" && sha256sum ./*/timeseries.csv ./*/metrics.json)
  (cd "$work/study" && sha256sum mass/runs.csv mass_analytic/runs.csv wind/runs.csv \
     envelope/envelope.csv compare/compare.csv tune/gains.yaml)
} | sed 's|  \./|  |' | sort -k2 > "$work/now.sha256"

if (( update )); then
  cp "$work/now.sha256" "$ref"
  echo "equivalence: recorded $(wc -l < "$ref") outputs in tests/equivalence.sha256"
  exit 0
fi
if diff -u "$ref" "$work/now.sha256"; then
  echo "equivalence: all $(wc -l < "$ref") outputs byte-identical"
else
  echo "equivalence: outputs differ from tests/equivalence.sha256 (see above)" >&2
  exit 1
fi
