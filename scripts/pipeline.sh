#!/usr/bin/env bash
# The pipeline as separate processes over loopback Fast DDS on one sequence of a RadarScenes-layout
# dataset (or one scene of a nuScenes root): static_map_exporter, dogm_node and dogm_recorder
# start, dogm_bridge replays the sequence; when it is done the rest are stopped with SIGTERM and
# every exit code is checked.
# Writes OUT_DIR/{metrics.json,report.md,objects.csv,static_map.bt,frames/,overview.gif,logs/}.
#
# Usage: scripts/pipeline.sh --dataset DIR --sequence NAME --out OUT_DIR
#        scripts/pipeline.sh --dataset NUSCENES_ROOT --scene NAME --out OUT_DIR
#                            [--mode radar_centric|hsbof_rs] [--domain N] [--rate X] [--no-render]
#                            [--secure KEYSTORE] [--live]
# dogm_node publishes a grid and the objects for every scan, so the recorder scores every scan
# like dogm_eval; --live runs the node's shipped output rates instead (config/dogm.yaml output:,
# grid at 20 Hz of scan time, objects with each grid) and the recorder scores the published ones.
# --scene: the scene is first written in the RadarScenes layout to OUT_DIR/dataset (dogm_convert),
# which the bridge and the recorder then read.
# --secure: DDS Security, each component with its identity folder KEYSTORE/<identity>
# (config/security/make_test_pki.sh layout: bridge, dogm_node, recorder, static_map_exporter).
# Binaries from build/bin of this repository (or $RDOGM_BIN). Domain from --domain, else
# ROS_DOMAIN_ID, else 0. Runs in its own loopback-only network namespace unless RDOGM_NO_NETNS=1
# (then the caller provides one).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,21p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; }
die() { echo "pipeline: $*" >&2; exit 2; }

dataset="" sequence="" scene="" out="" mode="radar_centric" domain="${ROS_DOMAIN_ID:-0}" rate="0" render=1
secure="" live=0
while [ $# -gt 0 ]; do
  case "$1" in
    --dataset) dataset="${2:-}"; shift 2 ;;
    --sequence) sequence="${2:-}"; shift 2 ;;
    --scene) scene="${2:-}"; shift 2 ;;
    --out) out="${2:-}"; shift 2 ;;
    --mode) mode="${2:-}"; shift 2 ;;
    --domain) domain="${2:-}"; shift 2 ;;
    --rate) rate="${2:-}"; shift 2 ;;
    --no-render) render=0; shift ;;
    --secure) secure="${2:-}"; shift 2 ;;
    --live) live=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) usage; die "unknown argument '$1'" ;;
  esac
done
[ -n "$dataset" ] || die "--dataset is required"
[ -n "$sequence" ] || [ -n "$scene" ] || die "--sequence (or --scene for a nuScenes root) is required"
[ -z "$sequence" ] || [ -z "$scene" ] || die "--sequence and --scene exclude each other"
[ -n "$out" ] || die "--out is required"
[ -d "$dataset" ] || die "dataset folder '$dataset' does not exist"
case "$mode" in radar_centric|hsbof_rs) ;; *) die "--mode must be radar_centric or hsbof_rs" ;; esac
[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] || die "domain id '$domain' is not in 0..232"
[ -z "$secure" ] || [ -d "$secure" ] || die "--secure: keystore folder '$secure' does not exist"

if [ "${RDOGM_NO_NETNS:-0}" != "1" ]; then
  export RDOGM_NO_NETNS=1
  exec bash "$root/scripts/netns.sh" bash "${BASH_SOURCE[0]}" --dataset "$dataset" \
    ${sequence:+--sequence "$sequence"} ${scene:+--scene "$scene"} --out "$out" --mode "$mode" --domain "$domain" --rate "$rate" \
    $([ "$render" = 1 ] || echo --no-render) ${secure:+--secure "$secure"} \
    $([ "$live" = 0 ] || echo --live)
fi

bin="${RDOGM_BIN:-$root/build/bin}"
for b in dogm_bridge dogm_node dogm_recorder static_map_exporter dogm_convert; do
  [ -x "$bin/$b" ] || die "missing executable $bin/$b (build first: cmake --build build)"
done
mkdir -p "$out/logs"
logs="$out/logs"
if [ -n "$scene" ]; then  # a nuScenes scene: read as a RadarScenes-layout dataset from here on
  rm -rf "$out/dataset"
  "$bin/dogm_convert" --nuscenes "$dataset" --scene "$scene" --out "$out/dataset" \
    >"$logs/dogm_convert.log" 2>&1 || { cat "$logs/dogm_convert.log" >&2; die "dogm_convert failed"; }
  dataset="$out/dataset" sequence="$scene"
fi

declare -A pids=()
stop_all() {
  for name in "${!pids[@]}"; do kill -KILL "${pids[$name]}" 2>/dev/null || true; done
}
trap stop_all EXIT

fail_component() {  # name, reason; the other components' logs follow (what they saw meanwhile)
  echo "pipeline: $1 failed ($2); last lines of $logs/$1.log:" >&2
  tail -n 20 "$logs/$1.log" >&2 || true
  for other in "$logs"/*.log; do
    [ "$other" = "$logs/$1.log" ] && continue
    echo "pipeline: last lines of $other:" >&2
    tail -n 8 "$other" >&2 || true
  done
  exit 1
}

start() {  # name, args...
  local name="$1"; shift
  "$bin/$name" "$@" >"$logs/$name.log" 2>&1 &
  pids[$name]=$!
}

check_alive() {
  for name in "${!pids[@]}"; do
    if ! kill -0 "${pids[$name]}" 2>/dev/null; then
      local rc=0
      wait "${pids[$name]}" || rc=$?
      unset "pids[$name]"
      fail_component "$name" "exited early with code $rc"
    fi
  done
}

wait_for_line() {  # name, text, timeout_s
  local deadline=$((SECONDS + $3))
  until grep -q "$2" "$logs/$1.log" 2>/dev/null; do
    check_alive
    [ $SECONDS -lt $deadline ] || fail_component "$1" "no '$2' within $3 s"
    sleep 0.1
  done
}

stop() {  # name, timeout_s: SIGTERM, wait, check exit code 0
  local name="$1" timeout="$2" pid="${pids[$1]}"
  kill -TERM "$pid" 2>/dev/null || true
  local deadline=$((SECONDS + timeout))
  while kill -0 "$pid" 2>/dev/null; do
    if [ $SECONDS -ge $deadline ]; then
      kill -KILL "$pid" 2>/dev/null || true
      fail_component "$name" "did not stop within $timeout s of SIGTERM"
    fi
    sleep 0.1
  done
  local rc=0
  wait "$pid" || rc=$?
  unset "pids[$name]"
  [ "$rc" -eq 0 ] || fail_component "$name" "exit code $rc"
}

echo "pipeline: $sequence of $dataset, mode $mode, domain $domain -> $out"
render_flag=()
[ "$render" = 1 ] && render_flag=(--render)
sec_exporter=() sec_node=() sec_recorder=() sec_bridge=()  # each component's identity folder
if [ -n "$secure" ]; then
  sec_exporter=(--secure "$secure/static_map_exporter") sec_node=(--secure "$secure/dogm_node")
  sec_recorder=(--secure "$secure/recorder") sec_bridge=(--secure "$secure/bridge")
fi
start static_map_exporter --out "$out/static_map.bt" --domain "$domain" "${sec_exporter[@]}"
output=(--grid-rate 0 --objects every_scan)
[ "$live" = 1 ] && output=()
start dogm_node --mode "$mode" --domain "$domain" "${output[@]}" "${sec_node[@]}"
start dogm_recorder --dataset "$dataset" --sequence "$sequence" --out "$out" --mode "$mode" \
  --domain "$domain" "${render_flag[@]}" "${sec_recorder[@]}"
wait_for_line dogm_recorder "ready" 60

# The bridge runs in the foreground; the others must stay alive meanwhile.
"$bin/dogm_bridge" --dataset "$dataset" --sequence "$sequence" --rate "$rate" --domain "$domain" \
  "${sec_bridge[@]}" >"$logs/dogm_bridge.log" 2>&1 &
bridge=$!
while kill -0 "$bridge" 2>/dev/null; do check_alive; sleep 0.2; done
rc=0; wait "$bridge" || rc=$?
[ "$rc" -eq 0 ] || fail_component dogm_bridge "exit code $rc"
echo "pipeline: $(grep -o 'done: [0-9]* scans published' "$logs/dogm_bridge.log" || echo 'bridge done')"

stop dogm_node 120          # processes what it already received, then exits
stop dogm_recorder 300      # writes objects.csv, metrics.json, report.md, frames
stop static_map_exporter 60 # final save of static_map.bt
trap - EXIT

# One animated overview of the rendered frames (ffmpeg from Debian, installed by bootstrap).
if [ "$render" = 1 ] && compgen -G "$out/frames/*.png" >/dev/null; then
  if command -v ffmpeg >/dev/null; then
    ffmpeg -loglevel error -y -framerate 8 -pattern_type glob -i "$out/frames/*.png" \
      -vf "scale=500:-2:flags=lanczos,split[s0][s1];[s0]palettegen=max_colors=64[p];[s1][p]paletteuse" \
      "$out/overview.gif.tmp.gif" >"$logs/ffmpeg.log" 2>&1 \
      && mv "$out/overview.gif.tmp.gif" "$out/overview.gif" \
      || { echo "pipeline: ffmpeg failed; last lines of $logs/ffmpeg.log:" >&2; tail -n 5 "$logs/ffmpeg.log" >&2; exit 1; }
  else
    echo "pipeline: ffmpeg not installed (scripts/bootstrap.sh installs it): no overview.gif" >&2
  fi
fi
echo "pipeline: outputs in $out"
