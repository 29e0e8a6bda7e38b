#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Simulated hosts on one machine for trying and testing the pipeline across machines: N network
# namespaces <prefix>h1..<prefix>hN, each with an interface eth0 (10.201.0.K/24) plugged into a
# bridge that lives in a namespace of its own (<prefix>sw), so no address or link appears outside
# the namespaces this script made. Needs root (CAP_NET_ADMIN).
#   bringup/netns_hosts.sh up PREFIX N         create (fails if PREFIX's namespaces exist)
#   bringup/netns_hosts.sh link PREFIX K down  cut host K's cable (its port on the bridge); up: plug it in
#   bringup/netns_hosts.sh down PREFIX N       remove everything (also after a partial up)
# Run a process on host K with: ip netns exec <prefix>hK env NBV_DDS_INTERFACE=eth0 \
#   CYCLONEDDS_URI=file://$PWD/bringup/cyclonedds_network.xml build/bin/<component> ...
set -euo pipefail
usage() { sed -n '3,11p' "$0"; exit "${1:-2}"; }
[ $# -ge 1 ] || usage
case "$1" in -h|--help) usage 0 ;; esac
[ $# -ge 3 ] || usage
action=$1 prefix=$2
case "$action" in
  up)
    n=$3
    [[ "$n" =~ ^[0-9]+$ ]] && [ "$n" -ge 1 ] && [ "$n" -le 200 ] || { echo "netns_hosts: N = '$n'; violated: 1 <= N <= 200" >&2; exit 2; }
    ip netns add "${prefix}sw"
    ip -n "${prefix}sw" link add br0 type bridge
    # Multicast (Cyclone's participant discovery) is flooded to every port, querier or not.
    ip -n "${prefix}sw" link set br0 type bridge mcast_snooping 0
    ip -n "${prefix}sw" link set br0 up
    ip -n "${prefix}sw" link set lo up
    for k in $(seq 1 "$n"); do
      host="${prefix}h${k}"
      ip netns add "$host"
      ip -n "${prefix}sw" link add "p${k}" type veth peer name eth0 netns "$host"
      ip -n "${prefix}sw" link set "p${k}" master br0 up
      ip -n "$host" addr add "10.201.0.${k}/24" dev eth0
      ip -n "$host" link set eth0 up
      ip -n "$host" link set lo up
    done
    ;;
  link)
    k=$3 state=${4:-}
    [ "$state" = up ] || [ "$state" = down ] || usage
    ip -n "${prefix}sw" link set "p${k}" "$state"
    ;;
  down)
    n=$3
    for k in $(seq 1 "$n"); do ip netns del "${prefix}h${k}" 2>/dev/null || true; done
    ip netns del "${prefix}sw" 2>/dev/null || true
    ;;
  *) usage ;;
esac
