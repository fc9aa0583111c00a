#!/usr/bin/env bash
# daemon_bench.sh: spmscand on the null driver at 100 kHz — wake-up latency beside cyclictest,
# output underruns, API round trips under 16 clients, emergency-stop latency beside a heavy
# request, RSS with and without mlockall — one JSON
# figure per line on stdout. Usage: bench/daemon_bench.sh [BUILD_DIR] (default build-bench).
# DAEMON_BENCH_SECONDS (60) sets each latency run (each side: engine, then cyclictest),
# DAEMON_BENCH_UNDERRUN_SECONDS (60) the underrun run; the whole takes ≈ 6 minutes. Timings are reported, never asserted.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/daemon_lib.sh
build=${1:-build-bench}
daemon=$build/daemon/spmscand
client=$build/bench/bench_daemon
secs=${DAEMON_BENCH_SECONDS:-60}
under_secs=${DAEMON_BENCH_UNDERRUN_SECONDS:-60}
priority=80

for f in "$daemon" "$client"; do
  [ -x "$f" ] || { echo "daemon_bench: $f is not built" >&2; exit 1; }
done
if ! command -v cyclictest >/dev/null; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "daemon_bench: installing rt-tests (cyclictest)" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends rt-tests >/dev/null
fi

tmp=$(mktemp -d /tmp/spmscand-bench-XXXXXX)
mkdir -p "$tmp/run" "$tmp/state"
sock=$tmp/run/spmscand.sock
pid=""
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid"; wait "$pid" || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# start_daemon PERIOD_S LEAD_PERIODS LOCK_MEMORY: the shipped config on the null driver, scanning
# its default frame.
start_daemon() {
  "$client" config config/spmscand.json "{
    \"engine\": {\"sample_rate_hz\": 100000, \"period_s\": $1, \"lead_periods\": $2,
                 \"rt_priority\": $priority, \"lock_memory\": $3},
    \"driver\": {\"name\": \"null\", \"options\": {}},
    \"api\": {\"socket_path\": \"$sock\", \"max_line_bytes\": 8388608},
    \"log_level\": \"warn\"}" >"$tmp/spmscand.json"
  bench_start_daemon "$daemon" "$tmp/spmscand.json" "$client" "$tmp/daemon.log"
  "$client" call "$sock" scan.start >/dev/null
}

stop_daemon() {
  kill -TERM "$pid"
  wait "$pid" || { echo "daemon_bench: spmscand exited with $?" >&2; cat "$tmp/daemon.log" >&2; }
  pid=""
}

# rss_figure LABEL VALUE_KB BASELINE_KB BASELINE_NAME
rss_figure() {
  printf '{"name":"daemon RSS while scanning, %s","value":%s,"unit":"kB","baseline":%s,"baseline_name":"%s","ratio":%s,"statistic":"VmRSS"}\n' \
    "$1" "$2" "$3" "$4" "$(awk "BEGIN{print $2/$3}")"
}
vmrss() { awk '/^VmRSS:/ {print $2}' "/proc/$pid/status"; }

# Wake-up latency: the engine's own histogram over a scanning run, then cyclictest alone at the
# same SCHED_FIFO priority and interval (one after the other: two RT loops on two cores would
# measure each other).
for hz in 1000 10000; do
  start_daemon "$(awk "BEGIN{print 1/$hz}")" 8 true
  sleep "$secs"
  "$client" call "$sock" status.get >"$tmp/status-$hz.json"
  stop_daemon
  # -h: 1 µs bins over the engine's range (rt::kLatencyRangeUs); beyond it, overflows.
  cyclictest -m -q -p "$priority" --policy=fifo -i $((1000000 / hz)) -D "${secs}s" -h 4096 \
    >"$tmp/cyclictest-$hz.txt"
  "$client" latency "$tmp/status-$hz.json" "${hz} Hz period, SCHED_FIFO $priority" \
    "$tmp/cyclictest-$hz.txt"
done

# API round trips with 16 clients while scanning, and the RSS without mlockall; then the
# emergency-stop latency beside another client's heavy request (a 200000-point model.fit).
start_daemon 0.001 8 false
"$client" rtt "$sock" 16 10
"$client" estop "$sock" 5
rss_unlocked=$(vmrss)
stop_daemon

# Underruns over a long run at a 1 ms period with a lead of 3 periods, with mlockall.
start_daemon 0.001 3 true
sleep 5
rss_locked=$(vmrss)
sleep $((under_secs - 5))
"$client" underruns "$sock" "${under_secs} s at 100 kHz, 1 ms period, lead 3 periods, null driver"
stop_daemon
rss_figure "mlockall on" "$rss_locked" "$rss_unlocked" "mlockall off"
