#!/usr/bin/env bash
# run.sh: builds the libFuzzer targets (clang 14, ASan + UBSan) in build-fuzz/ and runs each for a
# given time on a scratch copy of its corpus; prints executions, crashes, leaks and exit status.
# Usage: fuzz/run.sh [seconds-per-target] [target...]   (default: 60 s, every target)
# Env: FUZZ_JOBS (parallel build jobs, default 2), FUZZ_OUT (scratch dir, default
# build-fuzz/runs/<date>), FUZZ_MAX_LEN (libFuzzer -max_len, default 4096),
# FUZZ_ARGS (more libFuzzer flags). The repository's corpora are only read.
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
# -O1 with line tables: the usual fuzzing build (quick to compile, stack traces with lines).
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" \
  -DSPMSCAN_FUZZ=ON \
  -DSPMSCAN_TESTS=OFF -DCMAKE_CXX_COMPILER=clang++-14 "${launcher[@]}" >/dev/null
cmake --build "$build" -j"${FUZZ_JOBS:-2}" --target fuzz_all >/dev/null

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/fuzz/fuzz_*; do targets+=("$(basename "$f" | sed 's/^fuzz_//')"); done
fi

out=${FUZZ_OUT:-$build/runs/$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
"$root/fuzz/gen_regressions.sh" "$out/generated"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

printf '%-12s %10s %8s %8s %8s %9s %6s  %s\n' target execs exec/s crashes leaks timeouts status \
  "regressions (crashed/run)"
summary=()
for t in "${targets[@]}"; do
  bin=$build/fuzz/fuzz_$t
  [ -x "$bin" ] || { echo "fuzz: no target $t" >&2; exit 2; }
  work=$out/$t
  mkdir -p "$work/corpus" "$work/artifacts"
  # The corpus proper is the seed set plus what earlier runs found; the regressions (known
  # crashers, kept out so that fuzzing is not stopped by them) are replayed one by one first.
  find "$root/fuzz/corpus/$t" -maxdepth 1 -type f -exec cp -t "$work/corpus" {} +
  reg_run=0
  reg_crashed=0
  for f in "$root/fuzz/corpus/$t/regressions"/* "$out/generated/$t"/*; do
    [ -f "$f" ] || continue
    reg_run=$((reg_run + 1))
    if ! "$bin" -runs=1 "$f" >"$work/regression-$(basename "$f").log" 2>&1; then
      reg_crashed=$((reg_crashed + 1))
    fi
  done
  # -fork with -ignore_crashes: a crash is recorded and fuzzing goes on, so that one run finds
  # every crash it can, not just the first.
  set +e
  "$bin" "$work/corpus" -max_total_time="$seconds" -detect_leaks=1 -timeout=10 \
    -rss_limit_mb=4096 -max_len="${FUZZ_MAX_LEN:-4096}" -print_final_stats=1 \
    -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -artifact_prefix="$work/artifacts/" ${FUZZ_ARGS:-} >"$work/fuzz.log" 2>&1
  status=$?
  set -e
  # The fork loop's last status line: "#N: cov: … exec/s: R oom/timeout/crash: a/b/c …".
  last=$(grep -E '^#[0-9]+: cov:' "$work/fuzz.log" | tail -1 || true)
  execs=$(sed -nE 's/^#([0-9]+):.*/\1/p' <<<"$last")
  rate=$(sed -nE 's/.*exec\/s:? ([0-9]+).*/\1/p' <<<"$last")
  crashes=$(find "$work/artifacts" -name 'crash-*' | wc -l)
  leaks=$(find "$work/artifacts" -name 'leak-*' | wc -l)
  timeouts=$(find "$work/artifacts" -name 'timeout-*' | wc -l)
  ooms=$(find "$work/artifacts" -name 'oom-*' | wc -l)
  [ "$ooms" -eq 0 ] || crashes="$crashes+${ooms}oom"
  line=$(printf '%-12s %10s %8s %8s %8s %9s %6s  %s' "$t" "${execs:-?}" "${rate:-?}" "$crashes" \
    "$leaks" "$timeouts" "$status" "$reg_crashed/$reg_run")
  echo "$line"
  summary+=("$line")
done
echo "fuzz: logs, new corpus entries and artifacts in $out"
