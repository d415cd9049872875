#!/usr/bin/env bash
# config/deployments/sim_base.yaml runs: all six components become active, odometry, cup
# images, the head, stereo frames and the simulated clock flow, and SIGTERM stops the host cleanly.
set -u
host_bin="$1"; cli="$2"; config="$3"
domain="${LINEUP_DOMAIN:?}"
work="$(mktemp -d)"
"$host_bin" --config "$config" --domain "$domain" > "$work/host.log" 2>&1 &
pid=$!
fail() { echo "FAIL: $*"; cat "$work/host.log"; kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; rm -rf "$work"; exit 1; }

ok=0
for _ in $(seq 1 20); do
  "$cli" --domain "$domain" host list --wait 1 > "$work/hosts" 2>&1
  if [ "$(grep -c ' active' "$work/hosts")" -ge 6 ]; then ok=1; break; fi
  kill -0 "$pid" 2>/dev/null || fail "host exited"
done
cat "$work/hosts"
[ $ok -eq 1 ] || fail "host list did not show 6 active components"

for topic in base/odom cup/image head/state camera/stereo lineup/clock; do
  timeout 20 "$cli" --domain "$domain" topic echo "$topic" --json -n 1 > "$work/echo" 2>&1 || fail "no sample on $topic: $(cat "$work/echo")"
  echo "$topic: $(head -c 200 "$work/echo")"
done

kill -TERM "$pid"
wait "$pid"; rc=$?
[ $rc -eq 0 ] || fail "host exited with $rc after SIGTERM"
rm -rf "$work"
echo PASS
