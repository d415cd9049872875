#!/usr/bin/env bash
# Traces from the host: lineup_host with the simulator (trace_dir set, real time x4) and the
# base driver, stopped with SIGINT after a few seconds, leaves <trace_dir>/<scenario>.csv with
# samples up to the time it ran and a top-down PNG.
set -u
host_bin="$1"; scenario="$2"
domain="${LINEUP_DOMAIN:?}"
work="$(mktemp -d)"
fail() { echo "FAIL: $*"; cat "$work/host.log"; kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; rm -rf "$work"; exit 1; }
cat > "$work/host.yaml" <<YAML
host: {name: trace_test, clock: sim}
components:
  - {name: simulator, library: simulator,
     parameters: {scenario: '$scenario', real_time_factor: 4, camera_rate_hz: 0,
                  trace_dir: '$work/traces', trace_every_s: 0.5}}
  - {name: base, library: base_driver, parameters: {backend: sim}}
YAML
"$host_bin" --config "$work/host.yaml" --domain "$domain" > "$work/host.log" 2>&1 &
pid=$!
sleep 3
kill -0 "$pid" 2>/dev/null || fail "host exited early"
[ ! -e "$work/traces/wander.csv" ] || fail "trace written before the host stopped"
kill -INT "$pid"
wait "$pid"; rc=$?
[ $rc -eq 0 ] || fail "host exited with $rc after SIGINT"
csv="$work/traces/wander.csv"
[ -s "$csv" ] || fail "no trace CSV"
head -1 "$csv" | grep -q '^t_s,entity,id,x_m,y_m,theta_rad' || fail "bad CSV header: $(head -1 "$csv")"
rows=$(grep -c ',robot,' "$csv")
last=$(grep ',robot,' "$csv" | tail -1 | cut -d, -f1)
# 3 s of wall time at x4: about 12 s simulated, sampled every 0.5 s (+ start and end).
[ "$rows" -ge 10 ] || fail "only $rows robot rows"
awk -v t="$last" 'BEGIN { exit !(t >= 4.0) }' || fail "last sample at $last s"
png="$work/traces/wander.png"
[ -s "$png" ] || fail "no trace PNG"
[ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "not a PNG"
echo "trace: $rows robot rows up to $last s, PNG $(stat -c %s "$png") bytes"
rm -rf "$work"
echo PASS
