#!/bin/sh
# gen_regressions.sh: writes the regression inputs too big to commit (nesting 100 000 levels deep,
# ≈ 200 KB each: issue 10 H2) into OUTDIR/<target>/ — for the replay test (the build runs it) and
# for fuzz/run.sh. Usage: gen_regressions.sh OUTDIR [DEPTH]
set -eu
out=$1
depth=${2:-100000}
mkdir -p "$out/request" "$out/config" "$out/tunables" "$out/loop_params"

# rep STRING: STRING repeated DEPTH times.
rep() { head -c "$depth" /dev/zero | tr '\0' "$1"; }
arrays() { rep '['; rep ']'; }
objects() { rep '{' | sed 's/{/{"a":/g'; printf 1; rep '}'; }

{ printf '{"jsonrpc":"2.0","method":"status.get","params":'; arrays; printf ',"id":1}\n'; } \
  >"$out/request/deep_params_array"
{ printf '{"jsonrpc":"2.0","method":"scan.frame.set","params":'; objects; printf ',"id":2}\n'; } \
  >"$out/request/deep_params_object"
{ printf '{"jsonrpc":"2.0","method":"status.get","params":'; arrays; printf '}\n'; } \
  >"$out/request/deep_params_notification"
{ printf '[{"jsonrpc":"2.0","method":"drift.set","params":'; arrays; printf ',"id":3}]\n'; } \
  >"$out/request/deep_params_in_batch"
{ printf '{"jsonrpc":"2.0","method":"status.get","id":'; arrays; printf '}\n'; } \
  >"$out/request/deep_id"
{ arrays; printf '\n'; } >"$out/request/deep_bare_array"
{ printf '{"engine":'; objects; printf '}\n'; } >"$out/config/deep_engine"
{ printf '{"frame":'; objects; printf '}\n'; } >"$out/tunables/deep_frame"
{ printf '{"x":'; arrays; printf '}\n'; } >"$out/loop_params/deep_member"
