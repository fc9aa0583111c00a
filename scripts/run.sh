#!/usr/bin/env bash
# run.sh: the README's main command — install, build, and run spmscand on the simulated piezo.
# It starts the daemon, shows a short session with the `spmscan` client (info, one compensated
# frame with a progress bar, status, stop), then keeps the daemon running in the foreground
# until Ctrl-C (SIGINT ramps the outputs to park and exits 0). SPMSCAN_RUN_SECONDS=N stops it
# after N seconds instead (for unattended checks).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
bash scripts/build.sh

# The daemon's runtime and state directories, as systemd's RuntimeDirectory= and
# StateDirectory= would set them; here under out/ so that no root-owned paths are needed.
export RUNTIME_DIRECTORY="$PWD/out/run" STATE_DIRECTORY="$PWD/out/state"
mkdir -p "$RUNTIME_DIRECTORY" "$STATE_DIRECTORY"
socket="$RUNTIME_DIRECTORY/spmscand.sock"
spmscan() { ./build/cli/spmscan "$@"; }  # finds the socket through $RUNTIME_DIRECTORY

./build/daemon/spmscand &
daemon=$!
trap 'kill -TERM "$daemon" 2>/dev/null || true' EXIT
for _ in $(seq 100); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || { echo "run.sh: spmscand did not create $socket" >&2; exit 1; }

echo "== spmscan info"
spmscan info
echo "== spmscan scan frame set --lines 32   (a 1000 nm × 1000 nm frame of 8 s)"
spmscan scan frame set --lines 32
echo "== spmscan scan start --wait   (one frame on the simulated piezo, compensated)"
spmscan scan start --wait
echo "== spmscan status"
spmscan status
echo "== spmscan scan stop"
spmscan scan stop

echo "== spmscand is running on the simulated piezo; socket $socket"
echo "   try: RUNTIME_DIRECTORY=$RUNTIME_DIRECTORY ./build/cli/spmscan status   (Ctrl-C here stops it)"
if [ -n "${SPMSCAN_RUN_SECONDS:-}" ]; then
  sleep "$SPMSCAN_RUN_SECONDS"
  kill -TERM "$daemon"
fi
trap - EXIT
wait "$daemon"
