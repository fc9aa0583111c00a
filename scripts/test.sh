#!/usr/bin/env bash
# test.sh: the README's test command — install what is needed, build, and run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
bash scripts/build.sh
cd build
ctest --output-on-failure --timeout 300 -j"$(nproc)"
