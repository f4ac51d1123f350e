#!/usr/bin/env bash
# Runs a command inside a network namespace it makes for it: only the loopback
# interface, up, with the multicast route on it, so that LCM's udpm:// works
# and never reaches the host's interfaces (PLATFORM.md). It is a PID namespace
# too: when the command ends, the kernel ends every process it started, so
# nothing is left behind; the namespaces vanish with their last process.
#
#   test/netns_run.sh [--timeout SECONDS] -- COMMAND [ARGS...]
#
# Exits with the command's status (124 when it ran out of time). Needs root,
# or unprivileged user namespaces (then it maps the caller to root inside).
set -euo pipefail

timeout_s=60
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s="$2"; shift 2 ;;
    --) shift; break ;;
    *) break ;;
  esac
done
if [ $# -eq 0 ]; then
  echo "usage: $0 [--timeout SECONDS] -- COMMAND [ARGS...]" >&2
  exit 2
fi

user_ns=()
if [ "$(id -u)" -ne 0 ]; then user_ns=(--map-root-user); fi

# Inside: bring up lo, route multicast to it, then the command under a timeout
# (as the namespace's first process, whose end ends them all).
# shellcheck disable=SC2016
exec unshare --net --pid --fork --kill-child "${user_ns[@]}" -- /bin/bash -c '
  set -euo pipefail
  ip link set lo up
  ip route add 224.0.0.0/4 dev lo
  timeout_s="$1"; shift
  exec timeout --kill-after=5 "$timeout_s" "$@"
' netns_run "$timeout_s" "$@"
