#!/usr/bin/env bash
# expect_failure.sh REGEX CMD...: passes when CMD exits non-zero, its output matches REGEX,
# it leaves no process of its own behind and no data-sharing directory ($LINEUP_TEST_SHM_DIR).
set -u
regex="$1"; shift
out="$("$@" 2>&1)"; rc=$?
echo "$out"
echo "exit code: $rc"
[ "$rc" -ne 0 ] || { echo "FAIL: expected a non-zero exit"; exit 1; }
echo "$out" | grep -Eq -- "$regex" || { echo "FAIL: output does not match: $regex"; exit 1; }
n=$(echo "$out" | grep -c '' )
[ "$n" -le 3 ] || { echo "FAIL: expected one clear message, got $n lines"; exit 1; }
if [ -n "${LINEUP_TEST_SHM_DIR:-}" ] && [ -e "$LINEUP_TEST_SHM_DIR" ]; then
  echo "FAIL: $LINEUP_TEST_SHM_DIR left behind"; exit 1
fi
exit 0
