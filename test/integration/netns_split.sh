#!/usr/bin/env bash
# The robot's two-computer split, emulated with two Linux network namespaces joined by a veth
# pair: "base" runs config/deployments/split_base.yaml, "vision" split_vision.yaml, each with
# the two-computer DDS profile (config/dds/robot_two_computers.xml.template) bound to its own
# address. Passes when vision hears base over the veth link. Needs root; exits 77 (skipped)
# without it. The namespaces, addresses and processes are the test's own and are removed.
set -u
host_bin="$1"; root="$2"
domain="${LINEUP_DOMAIN:?}"
[ "$(id -u)" -eq 0 ] || { echo "SKIP: needs root for ip netns"; exit 77; }
command -v ip >/dev/null || { echo "SKIP: no ip (iproute2)"; exit 77; }

tag="lu$$"
ns_base="${tag}_base"; ns_vision="${tag}_vision"
base_ip=10.213.77.1; vision_ip=10.213.77.2
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  ip netns del "$ns_base" 2>/dev/null
  ip netns del "$ns_vision" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "== $f"; cat "$f"; done; exit 1; }

ip netns add "$ns_base" || { echo "SKIP: ip netns add is not permitted here"; exit 77; }
ip netns add "$ns_vision" || fail "ip netns add"
ip link add "${tag}a" type veth peer name "${tag}b" || fail "veth"
ip link set "${tag}a" netns "$ns_base"
ip link set "${tag}b" netns "$ns_vision"
ip -n "$ns_base" addr add "$base_ip/24" dev "${tag}a"
ip -n "$ns_vision" addr add "$vision_ip/24" dev "${tag}b"
for ns in "$ns_base" "$ns_vision"; do
  ip -n "$ns" link set lo up
done
ip -n "$ns_base" link set "${tag}a" up
ip -n "$ns_vision" link set "${tag}b" up

template="$root/config/dds/robot_two_computers.xml.template"
for who in base vision; do
  this=$([ $who = base ] && echo $base_ip || echo $vision_ip)
  sed -e "s/THIS_IP/$this/g" -e "s/BASE_IP/$base_ip/g" -e "s/VISION_IP/$vision_ip/g" "$template" > "$work/$who.xml"
done

run_in() {  # run_in NS WHO
  ip netns exec "$1" env LINEUP_DDS_PROFILES="$work/$2.xml" LINEUP_DDS_PROFILE=lineup_robot \
    LINEUP_SHM_DIR="/dev/shm/lineup_test_netns_$2_$$" \
    "$host_bin" --config "$root/config/deployments/split_$2.yaml" --domain "$domain" --run-for 8 \
    > "$work/$2.log" 2>&1
}
run_in "$ns_base" base & pids+=($!)
run_in "$ns_vision" vision & pids+=($!)
for p in "${pids[@]}"; do wait "$p" || fail "a host exited with $?"; done
pids=()

heard=$(grep -Eo 'heard [0-9]+ messages' "$work/vision.log" | grep -Eo '[0-9]+')
rx=$(ip -n "$ns_vision" -s link show "${tag}b" | awk '/RX:/ {getline; print $2; exit}')
echo "vision heard ${heard:-0} messages from base; ${rx:-0} packets crossed the link"
cat "$work/vision.log"
[ "${heard:-0}" -ge 10 ] || fail "vision heard ${heard:-no} messages"
[ "${rx:-0}" -ge 20 ] || fail "only ${rx:-0} packets on the link: the hosts did not talk over UDP"
echo "netns_split: OK"
