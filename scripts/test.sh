#!/usr/bin/env bash
# Quick start, command 2: set up, build, and run every test. Exits non-zero when any test fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
build="${LINEUP_BUILD_DIR:-$root/build}"
cd "$build"
ctest --output-on-failure --timeout 300 -j "$(nproc)" "$@"
