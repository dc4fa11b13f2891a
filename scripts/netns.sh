#!/usr/bin/env bash
# Runs a command in a private network namespace that has only loopback (with multicast routed to
# it), so DDS discovery and data never leave 127.0.0.0/8. Root uses `unshare -n`; other users an
# unprivileged user namespace (`unshare -rn`) where the kernel allows it.
# Usage: scripts/netns.sh CMD [ARGS...]
set -euo pipefail
if [ $# -eq 0 ]; then
  echo "usage: scripts/netns.sh CMD [ARGS...]" >&2
  exit 2
fi
setup='ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec "$@"'
if [ "$(id -u)" -eq 0 ]; then
  exec unshare -n -- sh -c "$setup" netns "$@"
fi
if unshare -rn true 2>/dev/null; then
  exec unshare -rn -- sh -c "$setup" netns "$@"
fi
echo "netns.sh: cannot create a loopback-only network namespace (need root or user namespaces)" >&2
exit 2
