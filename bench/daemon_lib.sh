# daemon_lib.sh: sourced by the bench scripts — starts spmscand in the bench's temporary dirs.

# bench_start_daemon DAEMON CONFIG CLIENT LOG: runs DAEMON on CONFIG with $tmp/run and
# $tmp/state as its runtime and state directories (stderr appended to LOG), sets $pid, and
# returns once CLIENT answers status.get on $sock; exits the script if the daemon dies first.
bench_start_daemon() {
  RUNTIME_DIRECTORY=$tmp/run STATE_DIRECTORY=$tmp/state "$1" --config "$2" 2>>"$4" &
  pid=$!
  for _ in $(seq 300); do
    "$3" call "$sock" status.get >/dev/null 2>&1 && break
    kill -0 "$pid" 2>/dev/null || { cat "$4" >&2; exit 1; }
    sleep 0.05
  done
}
