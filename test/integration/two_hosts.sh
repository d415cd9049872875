#!/usr/bin/env bash
# Two lineup_host processes on one machine talk over shared memory; the lineup tool sees both;
# SIGTERM shuts both down cleanly and leaves no shared-memory files behind.
set -u
host_bin="$1"; cli="$2"; dir="$3"
domain="${LINEUP_DOMAIN:?}"
work="$(mktemp -d)"
pids=()
fail() { echo "FAIL: $*"; for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$work"; exit 1; }

ls /dev/shm > "$work/shm_before"
"$host_bin" --config "$dir/host_a.yaml" --domain "$domain" > "$work/a.log" 2>&1 & pids+=($!)
"$host_bin" --config "$dir/host_b.yaml" --domain "$domain" > "$work/b.log" 2>&1 & pids+=($!)

# Both hosts and their components are seen through their heartbeats.
ok=0
for _ in $(seq 1 20); do
  "$cli" --domain "$domain" host list --wait 1 > "$work/hosts" 2>&1
  if grep -q "host_a" "$work/hosts" && grep -q "host_b" "$work/hosts" && [ "$(grep -c ' active' "$work/hosts")" -ge 2 ]; then ok=1; break; fi
done
cat "$work/hosts"
[ $ok -eq 1 ] || fail "host list did not show both hosts active"

"$cli" --domain "$domain" topic list --wait 2 > "$work/topics" 2>&1
cat "$work/topics"
grep -Eq "demo/chatter +lineup::msg::SpeechRequest +1 +1" "$work/topics" || fail "topic list lacks demo/chatter with 1 writer and 1 reader"
grep -q "lineup/heartbeat" "$work/topics" || fail "topic list lacks lineup/heartbeat"

timeout 20 "$cli" --domain "$domain" topic echo demo/chatter --json -n 3 > "$work/echo" 2>&1 || fail "echo failed: $(cat "$work/echo")"
cat "$work/echo"
[ "$(grep -c '"text":"one coffee #' "$work/echo")" -eq 3 ] || fail "echo --json did not print 3 samples"
timeout 20 "$cli" --domain "$domain" topic echo demo/chatter -n 1 > "$work/echo_text" 2>&1 || fail "echo (text) failed"
grep -Eq '^text: "one coffee #[0-9]+"' "$work/echo_text" || fail "readable echo lacks 'text:'"
grep -Eq '^  frame_id: "demo"' "$work/echo_text" || fail "readable echo lacks the nested header"

timeout 20 "$cli" --domain "$domain" topic hz demo/chatter --duration 3 > "$work/hz" 2>&1 || fail "hz failed"
cat "$work/hz"
rate=$(grep -Eo 'rate [0-9.]+' "$work/hz" | tail -1 | cut -d' ' -f2)
awk -v r="${rate:-0}" 'BEGIN { exit !(r > 5 && r < 60) }' || fail "hz measured ${rate:-nothing}, expected about 20 Hz"

kill -TERM "${pids[@]}"
for p in "${pids[@]}"; do wait "$p" || fail "a host exited with $? after SIGTERM"; done
pids=()
cat "$work/b.log"
heard=$(grep -Eo 'heard [0-9]+ messages' "$work/b.log" | grep -Eo '[0-9]+')
[ "${heard:-0}" -gt 10 ] || fail "host_b heard ${heard:-no} messages"

# New files in /dev/shm that no live process holds open were left behind by these processes
# (other programs on the machine may create files of their own meanwhile: those are in use).
in_use() { ls -l /proc/[0-9]*/fd 2>/dev/null | grep -q "/dev/shm/$1\$" || grep -qs "/dev/shm/$1\$" /proc/[0-9]*/maps; }
ls /dev/shm > "$work/shm_after"
leftover=""
# Fast DDS names a port's files by the port number, and domain d's ports are 7400 + 250 d .. + 249:
# port files of other domains belong to other programs (e.g. a trial run beside the tests).
ours_port() {
  local n; n=$(echo "$1" | sed -nE 's/^(sem\.)?fastrtps_port([0-9]+).*/\2/p')
  [ -z "$n" ] && return 0
  [ "$n" -ge $((7400 + 250 * domain)) ] && [ "$n" -lt $((7650 + 250 * domain)) ]
}
for f in $(comm -13 "$work/shm_before" "$work/shm_after"); do
  case "$f" in  # what these processes create: Fast DDS segments, ports, locks; our pool directory
    fastrtps_*|sem.fastrtps_*|"$(basename "${LINEUP_SHM_DIR:-none}")")
      ours_port "$f" && ! in_use "$f" && leftover="$leftover $f" ;;
  esac
done
[ -z "$leftover" ] || fail "shared-memory files left behind:$leftover"
rm -rf "$work"
echo "two_hosts: OK"
