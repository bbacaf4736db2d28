#!/usr/bin/env bash
# The installed package, as a user gets it (ctest: install_runs_without_source,
# install_find_package).
#
#   test_install.sh run      CMAKE BUILD_DIR SOURCE_DIR
#       cmake --install into a temporary prefix, then move the prefix elsewhere (so no path of
#       the build or of the install step can be used), unset QUADSIM_DATA_DIR and run the
#       installed quadsim from there on shipped scenarios of its own share folder: it must exit 0
#       and write metrics.json whose model path lies in the moved prefix; a run with video loads
#       the installed video module. The binary must not contain the source tree's data paths.
#   test_install.sh consumer CMAKE BUILD_DIR SOURCE_DIR
#       cmake --install into a temporary prefix, then configure and build tests/install/consumer
#       (find_package(quadsim), links quadsim::controller) against it and run it.
set -euo pipefail
mode=$1 cmake=$2 build=$3 src=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "test_install ($mode): $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$tmp/stage" >/dev/null

case $mode in
run)
  mv "$tmp/stage" "$tmp/moved"
  p=$tmp/moved
  q=$p/bin/quadsim
  [[ -x $q ]] || fail "bin/quadsim not installed"
  for f in share/quadsim/models/quadrotor.xml share/quadsim/apps/scenarios/setpoint.yaml \
           share/quadsim/apps/gains/thesis.yaml share/quadsim/apps/studies/mass.yaml \
           lib/cmake/quadsim/quadsim-config.cmake include/quadsim/controller/control/flight_loop.h \
           include/quadsim/plugin/quad_model.h include/quadsim/apps/io/scenario.h \
           lib/quadsim/libquadsim_video.so; do
    [[ -e $p/$f ]] || fail "$f not installed"
  done
  for d in "$src/models" "$src/apps/scenarios" "$src/apps/gains"; do
    if grep -aqF "$d" "$q"; then fail "bin/quadsim contains the source path $d"; fi
  done
  unset QUADSIM_DATA_DIR
  cd "$tmp"
  share=$p/share/quadsim
  # setpoint: the default model (looked up at run time); x_airframe: a relative model path.
  for s in setpoint x_airframe; do
    "$q" run "$share/apps/scenarios/$s.yaml" --out "$tmp/out/$s" --no-video --quiet \
        --set duration=0.5 --set figures.enabled=false || fail "$s.yaml: exit $?"
    [[ -s $tmp/out/$s/metrics.json ]] || fail "$s.yaml: no metrics.json"
    /usr/bin/python3 - "$tmp/out/$s/metrics.json" "$share/models/" <<'PY' || fail "$s.yaml: model not from the installed share folder"
import json, os, sys
j = json.load(open(sys.argv[1]))
model = os.path.realpath(j["scenario"]["model"])
sys.exit(0 if j["status"] == "ok" and model.startswith(os.path.realpath(sys.argv[2])) else 1)
PY
  done
  # A video: the moved binary finds its module in ../lib/quadsim.
  "$q" run "$share/apps/scenarios/setpoint.yaml" --out "$tmp/out/video" --quiet \
      --set duration=0.2 --set figures.enabled=false || fail "video run: exit $?"
  [[ -s $tmp/out/video/video.mp4 ]] || fail "video run: no video.mp4"
  # compare starts from the installed scenario folder and gains files.
  "$q" compare --out "$tmp/out/compare" --duration 0.2 --zoom 0.1,0.15 --no-hold --threads 1 --quiet >/dev/null \
      || fail "compare: exit $?"
  # (the tables name a shipped file by its path in the data folder, here the installed share
  # folder: the source tree is gone, so no other thesis.yaml could have been read)
  grep -qF ",apps/gains/thesis.yaml," "$tmp/out/compare/compare.csv" \
      || fail "compare: gains not named from the installed share folder"
  # The Python package (when the build has it): imported from the moved prefix, it finds the
  # installed models and flies a scenario with no source tree or QUADSIM_DATA_DIR.
  if [[ -d $build/python/quadsim ]]; then
    py=$p/lib/python3/dist-packages
    [[ -f $py/quadsim/__init__.py ]] || fail "the Python package is not installed"
    PYTHONPATH=$py /usr/bin/python3 - "$share" <<'PY' || fail "installed Python package: a flight failed"
import os, sys
import quadsim
share = os.path.realpath(sys.argv[1])
assert os.path.realpath(os.environ["QUADSIM_DATA_DIR"]) == share, os.environ["QUADSIM_DATA_DIR"]
r = quadsim.run(quadsim.load_scenario(os.path.join(share, "apps/scenarios/setpoint.yaml"),
                                      ["duration=0.3"]))
assert r.status == "ok", r
assert os.path.realpath(r.metrics["scenario"]["model"]).startswith(share), r.metrics["scenario"]["model"]
PY
  fi
  echo "test_install: the moved install ran setpoint, x_airframe, compare and Python from $share"
  ;;
consumer)
  # The consumer is compiled and linked with the build's own flags, so that the libraries of an
  # instrumented build (scripts/sanitize.sh) link into it.
  cache=$build/CMakeCache.txt
  cxxflags=$(sed -n 's/^CMAKE_CXX_FLAGS:[A-Z]*=//p' "$cache")
  ldflags=$(sed -n 's/^CMAKE_EXE_LINKER_FLAGS:[A-Z]*=//p' "$cache")
  "$cmake" -S "$src/tests/install/consumer" -B "$tmp/consumer" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$tmp/stage" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
      -DCMAKE_CXX_FLAGS="$cxxflags" -DCMAKE_EXE_LINKER_FLAGS="$ldflags" >/dev/null \
      || fail "configure failed"
  grep -q "^quadsim_DIR:PATH=$tmp/stage/" "$tmp/consumer/CMakeCache.txt" \
      || fail "find_package(quadsim) did not use the installed package"
  "$cmake" --build "$tmp/consumer" >/dev/null || fail "build failed"
  "$tmp/consumer/consumer" || fail "the consumer failed"
  ;;
*)
  fail "unknown mode"
  ;;
esac
