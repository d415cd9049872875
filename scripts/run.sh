#!/usr/bin/env bash
# Quick start, command 1: set up, build, and run the main job: the coffee errand in simulation
# (config/sim_coffee.yaml, paper Table 2), in one host process. It orders the coffee the way a
# user would (`lineup order coffee --wait`), shows the errand's progress as it goes, stops the
# host when the errand ends and leaves the trace of the run (CSV and a top-down PNG of the robot
# in line, like the paper's Figures 8 and 16) in $LINEUP_TRACE_DIR (default build/trace).
#   LINEUP_SCENARIO=scenarios/late_joiner.yaml scripts/run.sh     # another scenario
#   LINEUP_DEMO=1 scripts/run.sh                                  # the framework demo instead
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
build="${LINEUP_BUILD_DIR:-$root/build}"
host="$build/apps/lineup_host/lineup_host"
cli="$build/apps/lineup/lineup"
if [ -n "${LINEUP_DEMO:-}" ]; then
  exec "$host" --config "$root/config/deployments/demo.yaml" --run-for "${LINEUP_RUN_FOR:-10}" "$@"
fi

export LINEUP_DOMAIN="${LINEUP_DOMAIN:-7}"
trace_dir="${LINEUP_TRACE_DIR:-$build/trace}"
mkdir -p "$trace_dir"
config="$(mktemp /tmp/lineup_sim_coffee.XXXXXX.yaml)"
# The deployment with this run's scenario and trace directory.
sed -e "s|^\(\s*scenario:\).*|\1 ${LINEUP_SCENARIO:-scenarios/line_of_3.yaml}|" \
    -e "s|^\(\s*trace_dir:\).*|\1 $trace_dir|" "$root/config/sim_coffee.yaml" > "$config"

"$host" --config "$config" --domain "$LINEUP_DOMAIN" --log-level "${LINEUP_LOG_LEVEL:-warn}" &
host_pid=$!
cleanup() {
  if kill -0 "$host_pid" 2>/dev/null; then
    kill -INT "$host_pid"
    wait "$host_pid" || true
  fi
  rm -f "$config"
}
trap cleanup EXIT

status=0
"$cli" order coffee --wait || status=$?
cleanup
trap - EXIT
echo "trace of the run: $(ls "$trace_dir"/*.png 2>/dev/null | tr '\n' ' ')"
exit "$status"
