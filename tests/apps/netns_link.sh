#!/usr/bin/env bash
# The two nodes on two hosts of their own: network namespaces joined by a veth pair (addresses of the
# documentation range, 192.0.2.0/24, inside namespaces this script makes and removes), 20 % of the robot host's
# incoming UDP dropped by nftables (numgen random: this kernel has no netem) and 50 ms held on the trajectory's
# path by the camera node (perceive --inject-delay-ms). Runs `control` and `perceive` there for DURATION s.
# usage: netns_link.sh SONOPATH OUT_DIR DURATION   (root; exit 77 when ip netns or nft is not to be had)
set -euo pipefail
sonopath=$1 out=$2 duration=$3
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null || ! command -v nft >/dev/null; then
  echo "netns_link: skipped: needs root, ip and nft"
  exit 77
fi
tag=sp$$
cam=${tag}cam rob=${tag}rob
cleanup() {
  ip netns del "$cam" 2>/dev/null || true
  ip netns del "$rob" 2>/dev/null || true
}
trap cleanup EXIT
ip netns add "$cam" && ip netns add "$rob" || { echo "netns_link: skipped: ip netns add refused"; exit 77; }
ip link add "${tag}a" type veth peer name "${tag}b"
ip link set "${tag}a" netns "$cam"
ip link set "${tag}b" netns "$rob"
ip -n "$cam" addr add 192.0.2.1/24 dev "${tag}a"
ip -n "$rob" addr add 192.0.2.2/24 dev "${tag}b"
for ns in "$cam" "$rob"; do ip -n "$ns" link set lo up; done
ip -n "$cam" link set "${tag}a" up multicast on
ip -n "$rob" link set "${tag}b" up multicast on
ip netns exec "$rob" nft -f - <<'NFT'
table inet sonopath_loss {
  chain input {
    type filter hook input priority 0; policy accept;
    meta l4proto udp numgen random mod 100 < 20 counter drop
  }
}
NFT
uri() { echo "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"$1\"/></Interfaces></General></Domain></CycloneDDS>"; }
mkdir -p "$out"
ip netns exec "$rob" env CYCLONEDDS_URI="$(uri "${tag}b")" "$sonopath" control --no-realtime --backend sim \
  --scenario approach_only --duration "$duration" --domain 9 --out "$out/control" >"$out/control.log" 2>&1 &
c=$!
ip netns exec "$cam" env CYCLONEDDS_URI="$(uri "${tag}a")" "$sonopath" perceive --source sim --inject-delay-ms 50 \
  --domain 9 --out "$out/perceive" >"$out/perceive.log" 2>&1 &
p=$!
rc=0
wait "$c" || rc=$?
sleep 1
kill -INT "$p" 2>/dev/null || true
prc=0
wait "$p" || prc=$?
dropped=$(ip netns exec "$rob" nft list table inet sonopath_loss | grep -o 'packets [0-9]*' | head -n 1 || true)
echo "netns_link: control=$rc perceive=$prc nft_dropped='$dropped'"
cat "$out/control.log" "$out/perceive.log"
