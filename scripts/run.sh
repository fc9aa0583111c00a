#!/usr/bin/env bash
# run.sh: the README's main command — install, build, and run spmscan on its default loop:
# the PZT scanner of the 1995 paper, Fig. 4(a). Writes out/loop.svg and prints its properties.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
bash scripts/build.sh
mkdir -p out
loop=(--a 32.6 --bx 300 --by 955 --m 3 --n 1)
echo "== spmscan loop props (1995 Fig. 4(a): Leaf, a = 32.6 V, bx = 300 V, by = 955 nm, m = 3, n = 1)"
./build/cli/spmscan loop props "${loop[@]}"
./build/cli/spmscan loop plot "${loop[@]}" --title "PZT scanner, 1995 Fig. 4(a)" --out out/loop.svg
echo "== wrote out/loop.svg"
