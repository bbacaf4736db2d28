#!/usr/bin/env bash
# The main job: install what is missing, build, then fly the thesis's four trajectories
# (chapter 5.3) headless and write video, figures, time series and metrics under out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
for s in setpoint circle eight helix; do
  ./build/apps/quadsim run "apps/scenarios/$s.yaml" --out "out/$s" "$@"
done
echo "outputs: $(pwd)/out/{setpoint,circle,eight,helix}"
