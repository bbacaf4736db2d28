#!/usr/bin/env bash
# The layering rules of the layout, checked on the source tree (a ctest test):
#   - mj_step is called in one source file outside tests/: plugin/mujoco_plant.cc (the one
#     flight engine, controller/sim/flight.h, steps every plant through Plant::Step);
#   - only plugin/ sets MuJoCo's global callbacks (mjcb_*) and handlers (mju_user_*);
#   - controller/ includes nothing of MuJoCo, plugin/ or apps/ (configure refuses it too).
# Usage: check_layering.sh SOURCE_DIR
set -euo pipefail
cd "$1"
fail=0
steps=$(grep -rlE '^[^/]*\bmj_step[12]?\s*\(' --include='*.cc' --include='*.h' controller plugin apps || true)
if [[ $steps != plugin/mujoco_plant.cc ]]; then
  echo "mj_step must be called only in plugin/mujoco_plant.cc; found in: ${steps:-nothing}"
  fail=1
fi
setters=$(grep -rlE '^[^/]*\b(mjcb_[a-z_]+|mju_user_(error|warning))\s*=[^=]' --include='*.cc' \
          --include='*.h' controller apps || true)
if [[ -n $setters ]]; then
  echo "only plugin/ may set mjcb_* or mju_user_* (found in: $setters)"
  fail=1
fi
bad=$(grep -rnE '^\s*#\s*include\s*[<"](mujoco|plugin/|apps/)' controller || true)
if [[ -n $bad ]]; then
  echo "controller/ must not include MuJoCo, plugin/ or apps/:"
  echo "$bad"
  fail=1
fi
if (( fail )); then exit 1; fi
echo "layering: one mj_step (plugin/mujoco_plant.cc), callbacks set only in plugin/, controller/ pure"
