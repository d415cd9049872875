#!/usr/bin/env bash
# Deterministic lockstep, end to end: lineup_host with the simulator (lockstep: true, small
# stereo images at 5 Hz, trace_dir), base_driver, stereo_camera and a test component that drives
# on sonar, odometry and image brightness, run twice on wander.yaml (30 s simulated). Each run is stopped with SIGINT once the clock
# says the scenario is over; the simulator writes its trace (CSV + PNG) as the host shuts down.
# The two CSVs must be byte-identical, and the robot must have moved.
set -u
# With a 4th argument "loaded", the second run competes with three CPU hogs (known to differ
# now and then: see docs/simulator.md, "Lockstep"); ctest runs it unloaded.
host_bin="$1"; cli="$2"; scenario="$3"; load="${4:-}"
domain="${LINEUP_DOMAIN:?}"
work="$(mktemp -d)"
hogs=()
cleanup() { for p in "${hogs[@]}"; do kill "$p" 2>/dev/null; done; wait 2>/dev/null; rm -rf "$work"; }
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "== $f"; tail -20 "$f"; done; cleanup; exit 1; }

run() {  # run NAME
  local name="$1"
  cat > "$work/$name.yaml" <<YAML
host: {name: lockstep_$name, clock: sim}
components:
  - {name: simulator, library: simulator,
     parameters: {scenario: '$scenario', real_time_factor: 0, lockstep: true, camera_rate_hz: 5,
                  camera_width_px: 160, camera_height_px: 120, camera_focal_px: 125,
                  trace_dir: '$work/$name', trace_every_s: 0.1}}
  - {name: base, library: base_driver, parameters: {backend: sim}}
  - {name: stereo, library: stereo_camera, parameters: {backend: sim}}
  - {name: wanderer, library: fixture_lockstep_wanderer}
YAML
  local start=$SECONDS
  "$host_bin" --config "$work/$name.yaml" --domain "$domain" > "$work/$name.log" 2>&1 &
  local pid=$!
  local done=0
  for _ in $(seq 1 120); do
    kill -0 "$pid" 2>/dev/null || fail "$name: host exited early"
    if timeout 5 "$cli" --domain "$domain" topic echo lineup/clock --json -n 1 2>/dev/null | grep -Eq '"paused": *1'; then
      done=1; break
    fi
    sleep 0.5
  done
  [ $done -eq 1 ] || fail "$name: the scenario did not finish"
  kill -INT "$pid"
  wait "$pid"; local rc=$?
  [ $rc -eq 0 ] || fail "$name: host exited with $rc after SIGINT"
  [ -s "$work/$name/wander.csv" ] || fail "$name: no trace CSV"
  [ -s "$work/$name/wander.png" ] || fail "$name: no trace PNG"
  echo "$name: 30 s simulated and stopped in $((SECONDS - start)) s (wall)"
}

run a
if [ "$load" = loaded ]; then
  for _ in 1 2 3; do timeout 120 sh -c 'while :; do :; done' & hogs+=($!); done
fi
run b
rows=$(grep -c ',robot,' "$work/a/wander.csv")
[ "$rows" -ge 301 ] || fail "only $rows robot rows in the trace"
moved=$(awk -F, '$2=="robot" { if (n++ == 0) { x0=$4; y0=$5 } x=$4; y=$5 } END { print (sqrt((x-x0)^2+(y-y0)^2) > 1.0) ? 1 : 0 }' "$work/a/wander.csv")
[ "$moved" -eq 1 ] || fail "the robot did not move 1 m: the test component's commands did not arrive"
cmp "$work/a/wander.csv" "$work/b/wander.csv" || fail "the two traces differ"
echo "traces identical ($rows robot rows)"
cleanup
echo PASS
