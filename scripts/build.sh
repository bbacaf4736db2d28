#!/usr/bin/env bash
# Configure and build quadsim into ./build (Release). Used by run.sh and test.sh.
# ccache, when installed (scripts/setup.sh installs it), caches compilations across builds and
# across work trees of one checkout (CCACHE_BASEDIR makes its keys relative to the tree's parent).
set -euo pipefail
cd "$(dirname "$0")/.."
# Without ccache the launcher is set empty, so a build folder configured with it keeps building.
launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER= -DCMAKE_C_COMPILER_LAUNCHER=)
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(cd .. && pwd)}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" >/dev/null
cmake --build build -j"$(nproc)"
