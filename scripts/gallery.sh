#!/usr/bin/env bash
# gallery.sh: redraws the pictures of docs/gallery.md (docs/img/gallery/*.png) by spmscan.
# Usage: bash scripts/gallery.sh, from anywhere; BUILD=dir picks the build directory (default
# build), SPMSCAN=path uses that binary instead of building the spmscan target.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
if [[ -z ${SPMSCAN:-} ]]; then
  [[ -f $BUILD/CMakeCache.txt ]] || cmake -S . -B "$BUILD" >/dev/null
  cmake --build "$BUILD" -j2 --target spmscan >/dev/null
  SPMSCAN=$BUILD/cli/spmscan
fi
# The commands below are the ones docs/gallery.md shows under each picture.
spmscan() { "$SPMSCAN" "$@"; }

spmscan loop plot --params docs/img/gallery/params/fig01.json --title "Fig. 1: Leaf, Crescent, Classical" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig01.png
spmscan loop plot --params docs/img/gallery/params/fig02.json --title "Fig. 2: Classical, four odd harmonics" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig02.png
spmscan loop plot --params docs/img/gallery/params/fig03.json --title "Fig. 3: tilt by Δα1" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig03.png
spmscan loop plot --params docs/img/gallery/params/fig04.json --title "Fig. 4: curvature by Δα2" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig04.png
spmscan loop plot --params docs/img/gallery/params/fig05.json --title "Fig. 5: curvature by Δα3" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig05.png
spmscan loop plot --params docs/img/gallery/params/fig06a.json --title "Fig. 6a: Bat, k = 2" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig06a.png
spmscan loop plot --params docs/img/gallery/params/fig06b.json --title "Fig. 6b: Astro, k = 3" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig06b.png
spmscan loop plot --params docs/img/gallery/params/fig07.json --title "Fig. 7: Leaf + Classical" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig07.png
spmscan loop plot --params docs/img/gallery/params/fig08.json --title "Fig. 8: tilt by skew θ" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig08.png
spmscan loop plot --params docs/img/gallery/params/fig09a.json --title "Fig. 9a: skew κ, θ = 15°" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig09a.png
spmscan loop plot --params docs/img/gallery/params/fig09b.json --title "Fig. 9b: skew κ, θ = −15°" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig09b.png
spmscan loop plot --params docs/img/gallery/params/fig10.json --title "Fig. 10: six-segment loops, k = 12" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig10.png
spmscan loop plot --params docs/img/gallery/params/fig11.json --title "Fig. 11: loops on trapezoid pulses" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig11.png
spmscan loop plot --params docs/img/gallery/params/fig12a.json --title "Fig. 12a: Backlash-Relay-Backlash" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig12a.png
spmscan loop plot --params docs/img/gallery/params/fig12b.json --title "Fig. 12b: Backlash-Backlash" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig12b.png
spmscan loop plot --params docs/img/gallery/params/fig12c.json --title "Fig. 12c: Backlash-Relay" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig12c.png
spmscan loop plot --params docs/img/gallery/params/fig13.json --title "Fig. 13: Backlash-Backlash, Δα3" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig13.png
spmscan loop plot --params docs/img/gallery/params/fig14a.json --title "Fig. 14a: Backlash-Relay-Backlash, γ" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig14a.png
spmscan loop plot --params docs/img/gallery/params/fig14b.json --title "Fig. 14b: Backlash-Backlash, γ" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig14b.png
spmscan loop plot --params docs/img/gallery/params/fig14c.json --title "Fig. 14c: Backlash-Relay, γ" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig14c.png
spmscan loop plot --params docs/img/gallery/params/fig15.json --title "Fig. 15a–c: γ by rotation" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig15.png
spmscan loop plot --params docs/img/gallery/params/fig16.json --title "Fig. 16: Backlash-Backlash with gain" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig16.png
spmscan loop plot --params docs/img/gallery/params/fig17.json --title "Fig. 17: hybrid Classical, tilt θ" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig17.png
spmscan loop plot --params docs/img/gallery/params/fig18a.json --title "Fig. 18a: hybrid, gain γ" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig18a.png
spmscan loop plot --params docs/img/gallery/params/fig18b.json --title "Fig. 18b: hybrid, curvature κ" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig18b.png
spmscan loop plot --params docs/img/gallery/params/fig19a.json --title "Fig. 19a: Leaf on triangle pulses, Δα1" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig19a.png
spmscan loop plot --params docs/img/gallery/params/fig19b.json --title "Fig. 19b: inverse equations, Δα1" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig19b.png
spmscan loop plot --params docs/img/gallery/params/fig20_backlash.json --title "Fig. 20а, в, д: Backlash" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig20_backlash.png
spmscan loop plot --params docs/img/gallery/params/fig20_backlash_no_whiskers.json --title "Fig. 20б, г, е: without whiskers" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig20_backlash_no_whiskers.png
spmscan loop plot --params docs/img/gallery/params/fig20_relay.json --title "Fig. 20ё, з, й: non-ideal Relay" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig20_relay.png
spmscan loop plot --params docs/img/gallery/params/fig20_relay_no_whiskers.json --title "Fig. 20ж, и, к: Relay without whiskers" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig20_relay_no_whiskers.png
spmscan loop plot --params docs/img/gallery/params/fig20_rotation.json --title "Fig. 20 by rotation (2020:42)" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig20_rotation.png
spmscan loop plot --params docs/img/gallery/params/fig20_eq46.json --title "Fig. 20а–е by (2020:46)" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig20_eq46.png
spmscan loop plot --params docs/img/gallery/params/fig21.json --title "Fig. 21a: decomposition" --no-marks --width 640 --height 560 --scale 0.75 --out docs/img/gallery/fig21.png
spmscan loop plot --params docs/img/gallery/params/fig22.json --title "Fig. 22a, b: sums of two Backlash loops" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig22.png
spmscan loop plot --params docs/img/gallery/params/fig23.json --title "Fig. 23: threshold element" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig23.png
spmscan loop plot --params docs/img/gallery/params/fig24.json --title "Fig. 24a, b: shifted Backlash" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig24.png
spmscan loop plot --params docs/img/gallery/params/fig24_relay.json --title "Fig. 24c, d: shifted Relay (β = 89.5°)" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig24_relay.png
spmscan loop plot --params docs/img/gallery/params/fig25.json --title "Fig. 25a, b: three-level loops" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig25.png
spmscan loop plot --params docs/img/gallery/params/fig26a.json --title "Fig. 26a: double smooth loop" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig26a.png
spmscan loop plot --params docs/img/gallery/params/fig26b.json --title "Fig. 26b: double Backlash with gain" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig26b.png
spmscan loop plot --params docs/img/gallery/params/fig27.json --title "Fig. 27: double loop joined at x_max" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig27.png
spmscan loop plot --params docs/img/gallery/params/fig28.json --title "Fig. 28: Propeller by vertical split" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig28.png
spmscan loop plot --params docs/img/gallery/params/fig29a.json --title "Fig. 29a: Propeller by odd powers" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig29a.png
spmscan loop plot --params docs/img/gallery/params/fig29b.json --title "Fig. 29b: Propeller by a = 0 and Δα2" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig29b.png
spmscan loop plot --params docs/img/gallery/params/fig30.json --title "Fig. 30a, b: double Backlash with gain" --no-marks --width 640 --height 480 --scale 0.75 --out docs/img/gallery/fig30.png
spmscan loop plot --params docs/img/gallery/params/fig31a.json --title "Fig. 31a: triple smooth loop" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig31a.png
spmscan loop plot --params docs/img/gallery/params/fig31b.json --title "Fig. 31b: triple Backlash with gain" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig31b.png
spmscan loop plot --params docs/img/gallery/params/fig32a.json --title "Fig. 32a: long whiskers, smooth" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig32a.png
spmscan loop plot --params docs/img/gallery/params/fig32b.json --title "Fig. 32b: long whiskers, hybrid" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig32b.png
spmscan loop plot --params docs/img/gallery/params/fig33.json --title "Fig. 33: triple loop by vertical split" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig33.png
spmscan loop plot --params docs/img/gallery/params/fig34.json --title "Fig. 34: triple loop squeezed by Δα2" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig34.png
spmscan loop plot --params docs/img/gallery/params/fig35.json --title "Fig. 35: triple Backlash with gain" --width 640 --height 440 --scale 0.75 --out docs/img/gallery/fig35.png
