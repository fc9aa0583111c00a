#!/usr/bin/env bash
# build.sh: configure and build spmscan into build/ (warnings are errors), after bootstrap.sh.
#   usage: scripts/build.sh [extra cmake -D options]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSPMSCAN_WERROR=ON "$@" >/dev/null
cmake --build build -j"$(nproc)"
