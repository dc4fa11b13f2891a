#!/usr/bin/env bash
# The pipeline across three hosts: dogm_bridge on host A, dogm_node on host B, static_map_exporter
# and dogm_recorder on host C, each host a network namespace of its own joined by veth pairs to a
# Linux bridge (a virtual switch) in the test's namespace, addresses 10.213.0.1-3/24 only inside
# them, UDP only (config/dds/ecu_udp.xml), links shaped to 1 Gbit/s (htb) and, by the DDS link
# emulation, 1 % loss and 2 ms delay on every datagram received (RDOGM_DDS_LINK_EMULATION; this
# kernel has no `tc netem`). The bridge replays a simulated crossing car (five radars, 98 scans/s)
# in real time; the node publishes at its shipped output rates.
# Asserts: every scan the bridge published was used by the node, every grid and objects message
# reached its reliable readers (recorder frames = exporter grids = node grids, nothing given up),
# and the lag stayed bounded (the 10 s replay in at most 15 s; measured 10.5-12.5 s with the link
# emulation, 10.3-10.5 s without loss: docs/dds.md "Across ECUs").
# Must run as (namespace) root inside scripts/netns.sh (ctest does); removes its namespaces, veths
# and the bridge on exit (KEEP=1 keeps the work folder with the logs).
# Usage: across_hosts.sh BIN_DIR CONFIG_DIR DOMAIN
# RDOGM_ACROSS_HOSTS_PROFILE (a Fast DDS XML file) and RDOGM_ACROSS_HOSTS_LINK (an emulation spec)
# replace the shipped profile and "loss=0.01,delay_ms=2" for measurements.
set -euo pipefail
bin="$1" config="$2" domain="$3"
# Replay speed: real time; RDOGM_TEST_PLAY_RATE (scripts/test.sh: 0.2 for the sanitizer build,
# whose processes are several times slower) scales it and the lag bound.
rate="${RDOGM_TEST_PLAY_RATE:-1}"
work="$(mktemp -d /tmp/rdogm_across_hosts_XXXXXX)"
subnet=10.213.0
holders=()
children=()
cleanup() {
  for p in "${children[@]}"; do kill -9 "$p" 2>/dev/null || true; done
  for p in "${holders[@]}"; do kill -9 "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  ip link del rdogm_sw0 2>/dev/null || true
  [ "${KEEP:-0}" = 1 ] || rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() { echo "across_hosts: FAIL: $*" >&2; for f in "$work"/*.log; do [ -f "$f" ] || continue; echo "== $f" >&2; tail -5 "$f" >&2; done; exit 1; }

# ---- three hosts on a switch ----------------------------------------------------------------
# Never on the machine's own network: only inside a namespace of its own (scripts/netns.sh).
# The namespace it starts in must have loopback only (what scripts/netns.sh makes).
if ip -o link show | awk -F': ' '{print $2}' | grep -v -x lo | grep -q .; then
  fail "refusing to run beside real interfaces: run ctest inside scripts/netns.sh (loopback only)"
fi
ip link add rdogm_sw0 type bridge 2>/dev/null ||
  fail "cannot create a network bridge: needs root in a network namespace of its own (run ctest inside scripts/netns.sh, as scripts/test.sh does)"
ip link set rdogm_sw0 up
i=0
for h in a b c; do
  i=$((i + 1))
  unshare -n sleep 3600 &
  pid=$!
  holders+=("$pid")
  for _ in $(seq 100); do
    [ "$(readlink /proc/$pid/ns/net)" != "$(readlink /proc/self/ns/net)" ] && break
    sleep 0.01
  done
  ip link add "rdogm_p$h" type veth peer name "rdogm_h$h"
  ip link set "rdogm_p$h" master rdogm_sw0
  ip link set "rdogm_p$h" up
  ip link set "rdogm_h$h" netns "$pid"
  nsenter -t "$pid" -n sh -c "
    ip link set lo up &&
    ip link set rdogm_h$h name eth0 &&
    ip addr add $subnet.$i/24 dev eth0 &&
    ip link set eth0 multicast on up &&
    ip route add 224.0.0.0/4 dev eth0 &&
    tc qdisc add dev eth0 root handle 1: htb default 1 &&
    tc class add dev eth0 parent 1: classid 1:1 htb rate 1gbit ceil 1gbit"
  eval "host_$h=$pid"
done
# shellcheck disable=SC2154
nsenter -t "$host_a" -n ip -o -4 addr show dev eth0 | grep -q "$subnet.1/24" || fail "host a has no address"

# ---- the pipeline ---------------------------------------------------------------------------
export RDOGM_DDS_LINK_EMULATION="${RDOGM_ACROSS_HOSTS_LINK:-loss=0.01,delay_ms=2}"
profiles="${RDOGM_ACROSS_HOSTS_PROFILE:-$config/dds/ecu_udp.xml}"
dds=(--domain "$domain" --profiles "$profiles")
"$bin/dogm_sim" --scenario crossing_vehicle --sensors paper --duration 10 --out "$work/ds" \
  >"$work/sim.log" 2>&1 || fail "dogm_sim"
# In the background: the process itself (exec), so $! is its pid and SIGTERM reaches it.
on() { local host="$1"; shift; exec nsenter -t "$host" -n "$@"; }
# shellcheck disable=SC2154
on "$host_c" "$bin/static_map_exporter" --out "$work/map.bt" "${dds[@]}" >"$work/exporter.log" 2>&1 &
exporter=$!
children+=("$exporter")
on "$host_c" "$bin/dogm_recorder" --dataset "$work/ds" --sequence sequence_1 --out "$work/rec" \
  "${dds[@]}" >"$work/recorder.log" 2>&1 &
recorder=$!
children+=("$recorder")
# shellcheck disable=SC2154
on "$host_b" "$bin/dogm_node" "${dds[@]}" --log-period 1 >"$work/node.log" 2>&1 &
node=$!
children+=("$node")
for _ in $(seq 600); do
  grep -q ready "$work/recorder.log" 2>/dev/null && break
  kill -0 "$recorder" 2>/dev/null || fail "dogm_recorder ended"
  sleep 0.1
done
grep -q ready "$work/recorder.log" || fail "dogm_recorder not ready within 60 s"
for _ in $(seq 300); do
  grep -q 'grid writers matched 1' "$work/exporter.log" 2>/dev/null && break
  sleep 0.1
done
grep -q 'grid writers matched 1' "$work/exporter.log" || fail "exporter did not match the node"
sleep 1
start=$(date +%s.%N)
nsenter -t "$host_a" -n timeout 120 "$bin/dogm_bridge" --dataset "$work/ds" --sequence sequence_1 --rate "$rate" \
  "${dds[@]}" --wait-readers 1 >"$work/bridge.log" 2>&1 || fail "dogm_bridge"
end=$(date +%s.%N)
# SIGTERM (a process may have ended on its own: the recorder ends when the node has gone), then
# its exit code.
stop() {
  kill -TERM "$1" 2>/dev/null || true
  timeout 120 tail --pid="$1" -f /dev/null || fail "$2 did not stop"
  local rc=0
  wait "$1" || rc=$?
  [ "$rc" = 0 ] || fail "$2 exit code $rc"
}
stop "$node" dogm_node
stop "$recorder" dogm_recorder
stop "$exporter" static_map_exporter
children=()  # reaped: their pids are not theirs any more

# ---- checks ---------------------------------------------------------------------------------
published=$(grep -o 'done: [0-9]*' "$work/bridge.log" | grep -o '[0-9]*$')
read -r scans grids <<<"$(sed -n 's/.*stopped: \([0-9]*\) scans, \([0-9]*\) grids.*/\1 \2/p' "$work/node.log")"
given_up=$(sed -n 's/.*given up at shutdown \([0-9]*\) grids, \([0-9]*\) objects.*/\1 \2/p' "$work/node.log")
exporter_grids=$(sed -n 's/.*shutdown (signal 15): [0-9]* grids integrated, \([0-9]*\) received.*/\1/p' "$work/exporter.log")
frames=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['frames'])" "$work/rec/metrics.json")
wall=$(python3 -c "print(f'{$end - $start:.2f}')")
emulated=$(cat "$work"/*.log | grep -c "DDS link emulation on" || true)
echo "across_hosts: bridge published $published scans in $wall s; node used $scans, published $grids grids; exporter received $exporter_grids; recorder scored $frames frames; given up at shutdown: $given_up; link emulation on in $emulated processes"
[ -n "$published" ] && [ "$published" -gt 500 ] || fail "bridge published '$published' scans"
[ "$scans" = "$published" ] || fail "node used $scans of $published scans"
[ "$given_up" = "0 0" ] || fail "node gave up samples at shutdown: $given_up"
[ "$exporter_grids" = "$grids" ] || fail "exporter received $exporter_grids of $grids grids"
[ "$frames" = "$grids" ] || fail "recorder scored $frames frames of $grids published"
[ "$grids" -ge 190 ] || fail "only $grids grids for 10 s at 20 Hz"
[ "$emulated" -ge 4 ] || fail "link emulation not on in every process"
python3 -c "import sys; sys.exit(0 if $wall <= 15.0 / $rate else 1)" ||
  fail "replay took $wall s for a 10 s sequence at rate $rate"
echo "across_hosts: ok"
