#!/usr/bin/env bash
# The demo: installs what is missing, builds Release into build/, simulates the paper's first test
# (a car crossing in front of the ego vehicle at 30 km/h, the paper's five radars), runs the whole
# pipeline as separate processes over loopback Fast DDS, and prints the Table I / Table II summary.
# Usage: scripts/demo.sh [OUT_DIR]   (default out/demo). Running it twice works: each run starts a
# fresh map and fresh frames in OUT_DIR.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-out/demo}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
cd "$root"
t0=$SECONDS
stage() { echo "demo [$((SECONDS - t0)) s]: $*"; }

stage "1/5 bootstrap (Debian packages)"
bash scripts/bootstrap.sh

stage "2/5 build (Release, build/)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRDOGM_SKIP_DIRS= >/dev/null
cmake --build build -j2 --target dogm_sim dogm_bridge dogm_node dogm_recorder static_map_exporter dogm_eval >"$out/build.log" 2>&1 \
  || { tail -n 30 "$out/build.log" >&2; echo "demo: build failed (log: $out/build.log)" >&2; exit 1; }

stage "3/5 simulate crossing_vehicle with the paper's sensors"
rm -rf "$out/dataset"
build/bin/dogm_sim --scenario crossing_vehicle --sensors paper --seed 1 --out "$out/dataset"

stage "4/5 pipeline over Fast DDS (bridge -> dogm_node -> recorder, static map exporter)"
rm -rf "$out/frames" "$out/logs" "$out/static_map.bt" "$out/metrics.json" "$out/report.md" \
  "$out/objects.csv" "$out/overview.gif"
bash scripts/pipeline.sh --dataset "$out/dataset" --sequence sequence_1 --out "$out" \
  --domain "${ROS_DOMAIN_ID:-0}"

stage "5/5 results"
python3 - "$out/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
t1, t2 = m["table1"], m["table2"]
print(f"Table I ({m['mode']}, {m['frames']} frames over DDS): dx {t1['dx_m']:.2f} m, "
      f"dv {t1['dv_mps']:.2f} m/s, recall {100*t1['recall']:.1f} %, "
      f"precision {100*t1['precision']:.1f} %, particles {t1['mean_particles']:.0f}")
print("  paper, crossing vehicle: dx 1.2 m, dv 0.5 m/s, recall 97.0 %, precision 74.0 %, particles 1889")
classes = ["car", "large_vehicle", "two_wheeler", "pedestrian", "pedestrian_group"]
print("Table II (AP %): " + ", ".join(f"{c} {100*t2['ap'][c]:.1f}" for c in classes) +
      f", mAP {100*t2['map']:.1f}")
PY
echo
echo "demo: done in $((SECONDS - t0)) s. Outputs in $out:"
echo "  metrics.json report.md objects.csv static_map.bt overview.gif frames/ ($(ls "$out/frames" | wc -l) PNG) logs/"
