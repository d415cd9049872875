#!/usr/bin/env bash
# config/deployments/sim_vision.yaml runs as shipped: `lineup topic echo people/detections`
# shows people (in frame "base", with track ids), and SIGTERM stops the host cleanly.
set -u
host_bin="$1"; cli="$2"; config="$3"
domain="${LINEUP_DOMAIN:?}"
work="$(mktemp -d)"
"$host_bin" --config "$config" --domain "$domain" > "$work/host.log" 2>&1 &
pid=$!
fail() { echo "FAIL: $*"; cat "$work/host.log"; kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; rm -rf "$work"; exit 1; }

timeout 40 "$cli" --domain "$domain" topic echo people/detections --json -n 3 --timeout 30 > "$work/echo" 2>&1 \
  || fail "no people/detections: $(cat "$work/echo")"
last="$(tail -n 1 "$work/echo")"
echo "people/detections: $(echo "$last" | head -c 300)"
echo "$last" | grep -q '"frame_id":"base"' || fail "frame_id is not base"
echo "$last" | grep -q '"people":\[{' || fail "no person in the last sample"
echo "$last" | grep -q '"id":[1-9]' || fail "no track id"
if echo "$last" | grep -qiE 'nan|inf'; then fail "a non-finite value"; fi

kill -TERM "$pid"
wait "$pid"; rc=$?
[ $rc -eq 0 ] || fail "host exited with $rc after SIGTERM"
rm -rf "$work"
echo PASS
