#!/usr/bin/env bash
# load.sh: spmscand on the sim driver at 100 kHz, scanning, under 64 clients flooding status.get
# plus one subscriber that never reads, beside an unloaded run of the same script: status.get round
# trips of 1, 16 and 64 closed-loop clients (RTT_SECONDS, RTT_REPEATS), RT overruns,
# wake-up latency percentiles, status.get round trips, the stalled subscriber's drop, RSS before
# and after — one JSON figure per line on stdout (bench/bench_report.hpp's fields).
#   bench/load.sh [BUILD_DIR]                  the load (LOAD_SECONDS, default 20 s per window)
#   bench/load.sh [BUILD_DIR] --soak [MINUTES]  the soak (default 30): the same load the whole time,
#                                              (one client alone for its first fifth, the rtt
#                                              baseline), a new stalled subscriber each minute, one JSON line
#                                              per minute (RSS, descriptors, overruns, ...)
# BUILD_DIR (default build-bench) must hold spmscand, bench_daemon and load_client
# (-DSPMSCAN_BENCH=ON). Timings are reported, never asserted.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/daemon_lib.sh
build=build-bench
soak=""
while [ $# -gt 0 ]; do
  case $1 in
    --soak)
      soak=30
      if [ $# -gt 1 ] && [[ $2 =~ ^[0-9]+$ ]]; then soak=$2; shift; fi ;;
    *) build=$1 ;;
  esac
  shift
done
daemon=$build/daemon/spmscand
bench=$build/bench/bench_daemon
client=$build/bench/load_client
secs=${LOAD_SECONDS:-20}
clients=64
rate=50  # the stalled subscriber's push rate: api.max_status_rate_hz
for f in "$daemon" "$bench" "$client"; do
  [ -x "$f" ] || { echo "load: $f is not built (cmake --build $build --target spmscand bench_daemon load_client)" >&2; exit 1; }
done

tmp=$(mktemp -d /tmp/spmscand-load-XXXXXX)
sock=$tmp/run/spmscand.sock
pid=""
bg=()
cleanup() {
  for p in "${bg[@]}"; do kill "$p" 2>/dev/null || true; done
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid"; wait "$pid" || true; fi
  [ -n "${LOAD_KEEP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT

# start_daemon NAME: the shipped config at 100 kHz on the sim driver, room for the flood's clients,
# scanning its default frame; the log in $tmp/NAME.log.
start_daemon() {
  rm -rf "$tmp/run" "$tmp/state"
  mkdir -p "$tmp/run" "$tmp/state"
  log=$tmp/$1.log
  "$bench" config config/spmscand.json "{
    \"engine\": {\"sample_rate_hz\": 100000},
    \"driver\": {\"name\": \"sim\", \"options\": {}},
    \"api\": {\"socket_path\": \"$sock\", \"max_clients\": $((clients + 16)),
              \"max_status_rate_hz\": $rate},
    \"log_level\": \"warn\"}" >"$tmp/spmscand.json"
  bench_start_daemon "$daemon" "$tmp/spmscand.json" "$bench" "$log"
  "$bench" call "$sock" scan.start >/dev/null
  sleep 3  # the correction and approach, then frames
}

stop_daemon() {
  kill -TERM "$pid"
  wait "$pid" || { echo "load: spmscand exited with $?" >&2; cat "$log" >&2; }
  pid=""
}

vmrss() { awk '/^VmRSS:/ {print $2}' "/proc/$pid/status"; }
status() { "$bench" call "$sock" status.get >"$1"; }

if [ -n "$soak" ]; then
  start_daemon soak
  t0=$(date +%s)
  # bench_daemon rtt: one client alone for a fifth of the soak (its baseline), then the flood.
  "$bench" rtt "$sock" "$clients" "$((soak * 48))" >"$tmp/soak-rtt.json" &
  bg+=($!)
  rss0=$(vmrss)
  for m in $(seq 0 "$soak"); do
    wait_s=$((t0 + 60 * m - $(date +%s)))
    [ "$wait_s" -le 0 ] || sleep "$wait_s"
    "$client" sample "$sock" "$pid" "$(($(date +%s) - t0))" || echo '{"answered":false}'
    [ "$m" -eq "$soak" ] || { "$client" stall "$sock" "$rate" 55 >>"$tmp/soak-stall.json" & bg+=($!); }
  done
  wait "${bg[@]}" 2>/dev/null || true
  bg=()
  cat "$tmp/soak-rtt.json"
  drops=$(grep -c "dropped" "$log" || true)
  "$client" figure "stalled subscribers dropped in a ${soak}-minute soak" "$drops" clients \
    "$(wc -l <"$tmp/soak-stall.json")" "stalled subscribers started" "count of \"dropped\" in the log"
  "$client" figure "daemon RSS after a ${soak}-minute soak under load" "$(vmrss)" kB "$rss0" \
    "at the start of the soak" "VmRSS"
  stop_daemon
  exit 0
fi

# API round trips: status.get by 1, 16 and 64 closed-loop clients while scanning, RTT_REPEATS
# interleaved rounds of RTT_SECONDS each (medians, with the one-client baseline of the same run).
start_daemon api
"$client" rtt "$sock" "${RTT_SECONDS:-3}" "${RTT_REPEATS:-5}" "100 kHz sim scan"
stop_daemon

window=$((secs + secs / 4))  # bench_daemon rtt: one client alone for secs/4, then the flood for secs

# The unloaded run: scanning, nobody calling.
start_daemon unloaded
status "$tmp/u0.json"
sleep "$window"
status "$tmp/u1.json"
rss_unloaded=$(vmrss)
stop_daemon

# The loaded run: the flood and a subscriber that never reads.
start_daemon loaded
rss_before=$(vmrss)
status "$tmp/l0.json"
"$client" stall "$sock" "$rate" "$window" >"$tmp/stall.json" &
bg+=($!)
"$bench" rtt "$sock" "$clients" "$secs" >"$tmp/rtt.json"
status "$tmp/l1.json"
wait "${bg[@]}"
bg=()
rss_after=$(vmrss)
stop_daemon

label="$clients clients flooding status.get + 1 stalled subscriber, 100 kHz sim scan"
"$client" latency "$tmp/u0.json" "$tmp/u1.json" "$tmp/l0.json" "$tmp/l1.json" "$label"
cat "$tmp/rtt.json"
# The stalled subscriber: dropped after its bounded queue (and the socket's buffer) filled, and the
# daemon said so in its log.
queue=$(awk '/"send_queue_messages"/ {gsub(/[^0-9]/, ""); print}' config/spmscand.json)
read -r dropped after unread <<<"$(/usr/bin/python3 -c 'import json,sys; s=json.load(sys.stdin); print(int(s["dropped"]), s["after_s"], s["unread_lines"])' <"$tmp/stall.json")"
logged=$(grep -c "dropped" "$tmp/loaded.log" || true)
"$client" figure "stalled subscriber dropped after, $label" "$after" s \
  "$(awk "BEGIN{print $queue / $rate}")" "send_queue_messages / rate_hz (the queue alone)" \
  "dropped=$dropped, logged \"dropped\" $logged×, $unread pushes left unread in its socket"
"$client" figure "daemon RSS after the load, $label" "$rss_after" kB "$rss_before" \
  "before the load, same run" "VmRSS"
"$client" figure "daemon RSS after the unloaded window" "$rss_unloaded" kB "$rss_before" \
  "loaded run before the load" "VmRSS"
