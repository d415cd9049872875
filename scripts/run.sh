#!/usr/bin/env bash
# Quick start, command 1: set up, build, and run the main job.
# For now the main job is the framework demo (components talking through one host); the coffee
# errand in simulation replaces it when it exists. Runs for $LINEUP_RUN_FOR seconds (default
# 10; 0 runs until Ctrl-C).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
build="${LINEUP_BUILD_DIR:-$root/build}"
exec "$build/apps/lineup_host/lineup_host" --config "$root/config/deployments/demo.yaml" \
  --run-for "${LINEUP_RUN_FOR:-10}" "$@"
