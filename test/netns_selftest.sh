#!/usr/bin/env bash
# Checks test/netns_run.sh itself: inside, only lo (up) with the multicast
# route; the command's status comes out; a process the command leaves running
# is gone afterwards; a command that hangs is stopped by the timeout.
set -euo pipefail
harness="$(dirname "$0")/netns_run.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "netns_selftest: $*" >&2; exit 1; }

"$harness" -- /bin/bash -c 'ip -o link show > "$0/links"; ip route show table all > "$0/routes"' "$work"
[ "$(wc -l < "$work/links")" -eq 1 ] || fail "more than lo inside: $(cat "$work/links")"
grep -q '^1: lo: .*UP' "$work/links" || fail "lo is not up: $(cat "$work/links")"
grep -q '^224.0.0.0/4 dev lo' "$work/routes" || fail "no multicast route: $(cat "$work/routes")"

set +e
"$harness" -- /bin/bash -c 'exit 7'
status=$?
set -e
[ "$status" -eq 7 ] || fail "exit status $status, expected 7"

# A background sleeper; field 4 of /proc/self/stat (the host's procfs) is its
# host PID (cut's parent, the shell that then becomes sleep).
"$harness" -- /bin/bash -c '(cut -d" " -f4 /proc/self/stat > "$0/sleeper"; exec sleep 300) & sleep 0.5' "$work"
sleeper=$(cat "$work/sleeper")
[ -n "$sleeper" ] || fail "the sleeper did not start"
for _ in $(seq 50); do
  if [ ! -e "/proc/$sleeper" ] || ! grep -q '^sleep' "/proc/$sleeper/comm" 2>/dev/null; then break; fi
  sleep 0.1
done
if [ -e "/proc/$sleeper" ] && grep -q '^sleep' "/proc/$sleeper/comm" 2>/dev/null; then
  fail "process $sleeper outlived the namespace"
fi

set +e
"$harness" --timeout 1 -- sleep 30
status=$?
set -e
[ "$status" -eq 124 ] || fail "a hanging command gave $status, expected 124 (timeout)"
echo "netns_selftest: ok"
