#!/usr/bin/env bash
# An emulator executable starts, prints its pseudo-terminal's path, answers on it, and exits 0
# on SIGTERM. Usage: emulator_tool.sh <emulator> <probe bytes (printf format)> <expected reply regex>
set -u
emu="$1"; probe="$2"; expect="$3"
work="$(mktemp -d)"
"$emu" > "$work/out" 2> "$work/err" &
pid=$!
fail() { echo "FAIL: $*"; cat "$work/err"; kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; rm -rf "$work"; exit 1; }
for _ in $(seq 1 50); do [ -s "$work/out" ] && break; sleep 0.1; done
dev="$(head -n1 "$work/out")"
[ -c "$dev" ] || fail "no device path printed (got '$dev')"
stty -F "$dev" raw -echo 2>/dev/null
exec 3<>"$dev"
printf "$probe" >&3
timeout 1 cat <&3 > "$work/reply"
reply="$(tr -d '\000' < "$work/reply" | tr '\r' '\n' | head -c 300)"
exec 3>&-
echo "reply: $reply"
echo "$reply" | grep -Eq "$expect" || fail "unexpected reply to the probe"
kill -TERM "$pid"
wait "$pid"; rc=$?
rm -rf "$work"
[ $rc -eq 0 ] || { echo "FAIL: exit code $rc after SIGTERM"; exit 1; }
echo PASS
