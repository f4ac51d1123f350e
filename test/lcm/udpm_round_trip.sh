#!/usr/bin/env bash
# A udpm:// round trip between two processes: an echo and a ping (see
# lcm_udpm_peer.cpp). Run it inside test/netns_run.sh, never on the host's
# network (the peers refuse anyway). The echo is stopped by its PID.
#   udpm_round_trip.sh PATH/TO/lcm_udpm_peer
set -euo pipefail
peer="$1"
url="udpm://239.255.76.67:7667?ttl=0"

"$peer" echo "$url" 20 &
echo_pid=$!
trap 'kill -TERM "$echo_pid" 2>/dev/null || true; wait "$echo_pid" 2>/dev/null || true' EXIT
"$peer" ping "$url" 15
