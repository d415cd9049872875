#!/usr/bin/env bash
# The main job as shipped (quick start 1 without its set-up and build): lineup_host on
# config/sim_coffee.yaml, only its trace directory moved to a scratch one, and
# `lineup order coffee --wait`. Passes when the errand reports DONE and the trace PNG is written.
set -u
host_bin="$1"; cli_bin="$2"; config="$3"
domain="${LINEUP_DOMAIN:?}"
work="$(mktemp -d)"
pid=""
finish() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -INT "$pid"
    wait "$pid" 2>/dev/null
  fi
}
fail() { echo "FAIL: $*"; finish; tail -40 "$work/host.log"; rm -rf "$work"; exit 1; }
sed -e "s|^\(\s*trace_dir:\).*|\1 $work/traces|" "$config" > "$work/sim_coffee.yaml"
grep -q "trace_dir: $work/traces" "$work/sim_coffee.yaml" || fail "no trace_dir in $config"
"$host_bin" --config "$work/sim_coffee.yaml" --domain "$domain" --log-level info > "$work/host.log" 2>&1 &
pid=$!
LINEUP_DOMAIN="$domain" timeout 600 "$cli_bin" order coffee --wait > "$work/order.log" 2>&1
rc=$?
tail -3 "$work/order.log"
[ $rc -eq 0 ] || fail "lineup order coffee --wait exited with $rc"
grep -q "DONE" "$work/order.log" || fail "the errand did not report DONE"
finish
pid=""
png="$work/traces/line_of_3.png"
[ -s "$png" ] || fail "no trace PNG"
[ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "not a PNG"
rm -rf "$work"
echo PASS
