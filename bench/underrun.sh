#!/usr/bin/env bash
# underrun.sh: output underruns of spmscand with the DEFAULT config (config/spmscand.json: the sim
# driver at 100 kHz, its period and lead) while stress-ng loads every core, five runs of 60 s,
# beside an unloaded run of the same config; then the smallest lead (in periods) that gives 0
# underrun samples in all five loaded runs. One JSON figure per line on stdout.
# Usage: bench/underrun.sh [--quick] [BUILD_DIR] (default build-bench; spmscand and bench_daemon
# built). --quick: 3 runs of 5 s (a smoke test while developing, not the figure).
# UNDERRUN_RUNS and UNDERRUN_SECONDS override the counts; UNDERRUN_SWEEP=0 measures the default
# only (the sweep costs (1 + runs) × seconds per lead tried); UNDERRUN_LEADS="12 8" tries only
# those leads below the default. Timings are reported, never asserted.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/daemon_lib.sh
runs=${UNDERRUN_RUNS:-5}
secs=${UNDERRUN_SECONDS:-60}
if [ "${1:-}" = "--quick" ]; then
  runs=${UNDERRUN_RUNS:-3}
  secs=${UNDERRUN_SECONDS:-5}
  shift
fi
build=${1:-build-bench}
daemon=$build/daemon/spmscand
client=$build/bench/bench_daemon
for f in "$daemon" "$client"; do
  [ -x "$f" ] || { echo "underrun: $f is not built" >&2; exit 1; }
done
if ! command -v stress-ng >/dev/null; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "underrun: installing stress-ng" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends stress-ng >/dev/null
fi

default_lead=$(jq '.engine.lead_periods' config/spmscand.json)
period=$(jq '.engine.period_s' config/spmscand.json)
rate=$(jq '.engine.sample_rate_hz' config/spmscand.json)
driver=$(jq -r '.driver.name' config/spmscand.json)
cores=$(nproc)

tmp=$(mktemp -d /tmp/spmscand-underrun-XXXXXX)
mkdir -p "$tmp/run" "$tmp/state"
sock=$tmp/run/spmscand.sock
pid="" stress=""
cleanup() {
  if [ -n "$stress" ] && kill -0 "$stress" 2>/dev/null; then kill -TERM "$stress"; wait "$stress" || true; fi
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid"; wait "$pid" || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# run_once LEAD LOADED: the default config with engine.lead_periods = LEAD, scanning its default
# frame for $secs s (with stress-ng on every core when LOADED is 1); prints
# "underrun_samples samples overruns wake_latency_max_us fault".
run_once() {
  "$client" config config/spmscand.json "{\"engine\": {\"lead_periods\": $1},
    \"api\": {\"socket_path\": \"$sock\"}, \"log_level\": \"warn\"}" >"$tmp/spmscand.json"
  rm -rf "$tmp/state" && mkdir -p "$tmp/state"
  bench_start_daemon "$daemon" "$tmp/spmscand.json" "$client" "$tmp/daemon.log"
  if [ "$2" = 1 ]; then
    stress-ng --cpu "$cores" --timeout $((secs + 30))s --quiet >/dev/null 2>&1 &
    stress=$!
    sleep 1  # the load is up before the scan starts
  fi
  "$client" call "$sock" scan.start >/dev/null
  sleep "$secs"
  "$client" call "$sock" status.get >"$tmp/status.json"
  if [ -n "$stress" ]; then kill -TERM "$stress"; wait "$stress" || true; stress=""; fi
  kill -TERM "$pid"
  wait "$pid" || echo "underrun: spmscand exited with $?" >&2
  pid=""
  jq -r '[.underrun_samples, .samples, .overruns, .wake_latency.max_us, .fault.text] | @tsv' \
    "$tmp/status.json"
}

# measure LEAD LABEL [FIRST_FAIL]: one unloaded run and $runs loaded runs (with FIRST_FAIL = 1,
# stopping at the first loaded run with underruns); sets $baseline, $loaded (comma-separated
# underrun samples per run), $worst (their maximum) and prints the figure.
measure() {
  local lead=$1 line u n o w f
  line=$(run_once "$lead" 0)
  read -r baseline n o w f <<<"$line"
  echo "underrun: lead $lead unloaded: underruns=$baseline samples=$n overruns=$o wake_max_us=$w fault=$f" >&2
  loaded="" wakes="" worst=0
  for _ in $(seq "$runs"); do
    line=$(run_once "$lead" 1)
    read -r u n o w f <<<"$line"
    echo "underrun: lead $lead loaded: underruns=$u samples=$n overruns=$o wake_max_us=$w fault=$f" >&2
    loaded="$loaded${loaded:+,}$u"
    wakes="$wakes${wakes:+,}$w"
    [ "$u" -gt "$worst" ] && worst=$u
    [ "${3:-0}" = 1 ] && [ "$worst" -gt 0 ] && break
  done
  printf '{"name":"output underruns, %s config: lead %s × %s s period, %s driver, %s Hz, stress-ng on %s cores","value":%s,"unit":"samples","runs":[%s],"wake_latency_max_us":[%s],"seconds_per_run":%s,"baseline":%s,"baseline_name":"the same config unloaded, one %s s run","statistic":"max of %s loaded runs"}\n' \
    "$2" "$lead" "$period" "$driver" "$rate" "$cores" "$worst" "$loaded" "$wakes" "$secs" "$baseline" \
    "$secs" "$(awk -F, '{print NF}' <<<"$loaded")"
}

# The default config, then the smallest lead with 0 in every loaded run: downwards from the
# default while it holds, upwards when the default does not.
measure "$default_lead" default
[ "${UNDERRUN_SWEEP:-1}" = 0 ] && exit 0
smallest=""
if [ -n "${UNDERRUN_LEADS:-}" ]; then  # only these leads, largest first (a shorter sweep)
  [ "$worst" -eq 0 ] && smallest=$default_lead
  for lead in $(tr ' ' '\n' <<<"$UNDERRUN_LEADS" | sort -rn); do
    measure "$lead" "default (lead changed)" 1
    [ "$worst" -eq 0 ] || break
    smallest=$lead
  done
elif [ "$worst" -eq 0 ]; then
  smallest=$default_lead
  for ((lead = default_lead - 1; lead >= 1; --lead)); do
    measure "$lead" "default (lead changed)" 1
    [ "$worst" -eq 0 ] || break
    smallest=$lead
  done
else
  for ((lead = default_lead + 1; lead <= 64; ++lead)); do
    measure "$lead" "default (lead changed)" 1
    if [ "$worst" -eq 0 ]; then smallest=$lead; break; fi
  done
fi
printf '{"name":"smallest lead with 0 underrun samples in all %s loaded runs of %s s (%s Hz, %s s period, stress-ng on %s cores%s)","value":%s,"unit":"periods","baseline":%s,"baseline_name":"the default lead_periods","statistic":"smallest passing"}\n' \
  "$runs" "$secs" "$rate" "$period" "$cores" "${UNDERRUN_LEADS:+, of the leads $UNDERRUN_LEADS}" \
  "${smallest:-null}" "$default_lead"
