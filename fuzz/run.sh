#!/usr/bin/env bash
# run.sh: builds the libFuzzer targets (clang 14, ASan + UBSan) in build-fuzz/ and runs each for a
# given time on a scratch copy of its corpus; prints executions, crashes, leaks and exit status.
# Usage: fuzz/run.sh [seconds-per-target] [target...]   (default: 60 s, every target)
# Env: FUZZ_JOBS (parallel build jobs, default 2), FUZZ_OUT (scratch dir, default
# build-fuzz/runs/<date>), FUZZ_MAX_LEN (libFuzzer -max_len, default 4096), FUZZ_ARGS (more
# libFuzzer flags, e.g. -runs=1000000), FUZZ_PARALLEL (targets run at a time, default 1),
# FUZZ_FORK (1, the default: -fork=1 -ignore_crashes, one run collects every crash; 0: a single
# process, faster, stops at the first finding), FUZZ_BUILD (0: use the targets already built).
# Exit status 0 only when every target ran with no crash, leak, timeout or failing regression.
# The repository's corpora are only read.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
build=$root/build-fuzz

# clang 14 and the fuzzer/sanitizer runtimes (libclang-rt-14-dev is only a Recommends of clang:
# name it). Not in scripts/bootstrap.sh: the CI build is g++ only.
need=()
for p in clang-14 libfuzzer-14-dev libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "fuzz: installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# -O1 with line tables: the usual fuzzing build (quick to compile, stack traces with lines). Only
# the fuzz targets and the libraries they link are built (no tests, no daemon binaries).
mkdir -p "$build"
if [ "${FUZZ_BUILD:-1}" = 1 ] && ! { cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=None \
         -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" -DSPMSCAN_FUZZ=ON -DSPMSCAN_TESTS=OFF \
         -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" &&
       cmake --build "$build" -j"${FUZZ_JOBS:-2}" --target fuzz_all; } >"$build/build.log" 2>&1; then
  tail -40 "$build/build.log" >&2
  echo "fuzz: the build failed (log: $build/build.log)" >&2
  exit 2
fi

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/fuzz/fuzz_*; do targets+=("$(basename "$f" | sed 's/^fuzz_//')"); done
fi
for t in "${targets[@]}"; do
  [ -x "$build/fuzz/fuzz_$t" ] || { echo "fuzz: no target $t" >&2; exit 2; }
done

out=${FUZZ_OUT:-$build/runs/$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
"$root/fuzz/gen_regressions.sh" "$out/generated"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# run_target T: replays T's regressions, fuzzes it, and writes its summary line into
# $out/T/summary and its verdict ("ok" or "fail") into $out/T/verdict.
run_target() {
  local t=$1 bin=$build/fuzz/fuzz_$1 work=$out/$1
  mkdir -p "$work/corpus" "$work/artifacts"
  # The corpus proper is the seed set plus what earlier runs found; the regressions (known
  # crashers, kept out so that fuzzing is not stopped by them) are replayed one by one first.
  find "$root/fuzz/corpus/$t" -maxdepth 1 -type f -exec cp -t "$work/corpus" {} +
  local reg_run=0 reg_crashed=0 f
  for f in "$root/fuzz/corpus/$t/regressions"/* "$out/generated/$t"/*; do
    [ -f "$f" ] || continue
    reg_run=$((reg_run + 1))
    if ! "$bin" -runs=1 "$f" >"$work/regression-$(basename "$f").log" 2>&1; then
      reg_crashed=$((reg_crashed + 1))
      echo "fuzz: $t: regression $f fails (log: $work/regression-$(basename "$f").log)" >&2
    fi
  done
  # -fork with -ignore_crashes: a crash is recorded and fuzzing goes on, so that one run finds
  # every crash it can, not just the first (each job is a fresh process: slower). -runs (in FUZZ_ARGS) is counted by the fork parent
  # over all its jobs.
  local t0 t1 status
  t0=$(date +%s)
  set +e
  local fork=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  [ "${FUZZ_FORK:-1}" = 1 ] || fork=()
  "$bin" "$work/corpus" -max_total_time="$seconds" -detect_leaks=1 -timeout=10 \
    -rss_limit_mb=4096 -max_len="${FUZZ_MAX_LEN:-4096}" -print_final_stats=1 "${fork[@]}" \
    -artifact_prefix="$work/artifacts/" ${FUZZ_ARGS:-} >"$work/fuzz.log" 2>&1
  status=$?
  set -e
  t1=$(date +%s)
  # The fork parent's status line after each job (libFuzzer 14, FuzzerFork.cpp):
  # "#N: cov: C ft: F corp: K exec/s: R oom/timeout/crash: a/b/c time: Ts job: J dft_time: D"
  # (older versions print "exec/s R"). N counts every job's executions; R is the last job's own
  # rate, so the rate printed here is N / T. Its crash count includes the leaks (a child that
  # finds a leak exits non-zero); the artifacts tell them apart.
  local last execs secs rate line_crashes line_timeouts line_ooms crashes leaks timeouts ooms
  last=$(grep -E '^#[0-9]+: cov:' "$work/fuzz.log" | tail -1 || true)
  execs=$(sed -nE 's/^#([0-9]+): .*/\1/p' <<<"$last")
  secs=$(sed -nE 's/.* time: ([0-9]+)s.*/\1/p' <<<"$last")
  read -r line_ooms line_timeouts line_crashes < <(sed -nE \
    's/.*oom\/timeout\/crash: ([0-9]+)\/([0-9]+)\/([0-9]+).*/\1 \2 \3/p' <<<"$last") || true
  rate=?
  if [ -n "$execs" ] && [ -n "$secs" ] && [ "$secs" -gt 0 ]; then rate=$((execs / secs)); fi
  # Without fork (FUZZ_FORK=0) the one process prints its final stats instead.
  if grep -q '^stat::number_of_executed_units:' "$work/fuzz.log"; then
    execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$work/fuzz.log" | tail -1)
    rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$work/fuzz.log" | tail -1)
  fi
  crashes=$(find "$work/artifacts" -name 'crash-*' | wc -l)
  leaks=$(find "$work/artifacts" -name 'leak-*' | wc -l)
  timeouts=$(find "$work/artifacts" -name 'timeout-*' | wc -l)
  ooms=$(find "$work/artifacts" -name 'oom-*' | wc -l)
  # A leak found at exit (no artifact) is in the log: the fork parent echoes each job's
  # "ERROR:" lines, a single process prints its own.
  local leak_reports
  leak_reports=$(grep -c 'ERROR: LeakSanitizer' "$work/fuzz.log" || true)
  [ "$leak_reports" -le "$leaks" ] || leaks=$leak_reports
  # A failing job that left no artifact (e.g. an abort outside an input) still counts.
  local failed=$(( ${line_crashes:-0} + ${line_timeouts:-0} + ${line_ooms:-0} ))
  local found=$((crashes + leaks + timeouts + ooms))
  [ "$failed" -le "$found" ] || crashes=$((crashes + failed - found))
  local verdict=ok
  # A run ends with the fork parent's "INFO: exiting: 0" or the single process's "Done N runs".
  if [ -z "$execs" ] || [ $((crashes + leaks + timeouts + ooms + reg_crashed)) -ne 0 ] ||
     [ "$status" -ne 0 ] || ! grep -qE '^(INFO: exiting: |Done [0-9]+ runs)' "$work/fuzz.log"; then
    verdict=fail
  fi
  local crash_col=$crashes
  [ "$ooms" -eq 0 ] || crash_col="$crashes+${ooms}oom"
  printf '%-12s %10s %8s %8s %6s %9s %7s %6s %6s  %s\n' "$t" "${execs:-?}" "$rate" "$crash_col" \
    "$leaks" "$timeouts" "$((t1 - t0))s" "$status" "$verdict" "$reg_crashed/$reg_run" \
    >"$work/summary"
  echo "$verdict" >"$work/verdict"
}

header=$(printf '%-12s %10s %8s %8s %6s %9s %7s %6s %6s  %s' target execs exec/s crashes leaks \
  timeouts wall status result "regressions (failed/run)")
echo "$header"
# FUZZ_PARALLEL targets at a time (default 1; 2 on two idle cores).
parallel=${FUZZ_PARALLEL:-1}
running=0
for t in "${targets[@]}"; do
  if [ "$running" -ge "$parallel" ]; then
    wait -n || true
    running=$((running - 1))
  fi
  run_target "$t" &
  running=$((running + 1))
done
wait || true

fail=0
{
  echo "$header"
  for t in "${targets[@]}"; do
    if [ -f "$out/$t/summary" ]; then
      cat "$out/$t/summary"
      [ "$(cat "$out/$t/verdict" 2>/dev/null)" = ok ] || fail=1
    else
      echo "$t: no summary (the run did not finish)"
      fail=1
    fi
  done
} >"$out/summary.txt"
tail -n +2 "$out/summary.txt"
echo "fuzz: logs, new corpus entries and artifacts in $out (summary.txt)"
exit "$fail"
