#!/usr/bin/env bash
# Regenerates the seed corpus of the fuzz targets (tests/fuzz/corpus/<target>/) from dogm_sim
# output: 0.03 s of the crossing_vehicle scenario (three scans, one per sensor), so every seed
# stays a few KB. The HDF5 seeds are dogm_sim's radar_data.h5 re-laid out by h5repack (dogm_sim
# writes 4096-row chunks, 450 KB even for a few rows): contiguous, and in 8-row chunks.
# Usage: tests/fuzz/make_corpus.sh BIN_DIR FUZZ_BIN_DIR
#   BIN_DIR holds dogm_sim (e.g. build/bin), FUZZ_BIN_DIR fuzz_make_seeds (e.g. build-fuzz/fuzz).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${1:?usage: make_corpus.sh BIN_DIR FUZZ_BIN_DIR}"
fuzz_bin="${2:?usage: make_corpus.sh BIN_DIR FUZZ_BIN_DIR}"
corpus="$root/tests/fuzz/corpus"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

"$bin/dogm_sim" --scenario crossing_vehicle --duration 0.03 --seed 1 --out "$tmp/ds" >/dev/null
# Only the folders made here: corpus/radar_pcd holds hand-made PCD seeds (no dogm_sim output).
rm -rf "$corpus/radarscenes_json" "$corpus/radarscenes_hdf5" "$corpus/ros2_input" \
       "$corpus/radar_scan"
mkdir -p "$corpus/radarscenes_json" "$corpus/radarscenes_hdf5"
cp "$tmp/ds/sensors.json" "$tmp/ds/sequences.json" "$tmp/ds/sequence_1/scenes.json" \
   "$corpus/radarscenes_json/"
h5repack -l CONTI "$tmp/ds/sequence_1/radar_data.h5" "$corpus/radarscenes_hdf5/radar_data.h5"
h5repack -l CHUNK=8 "$tmp/ds/sequence_1/radar_data.h5" \
         "$corpus/radarscenes_hdf5/radar_data_chunked.h5"
"$fuzz_bin/fuzz_make_seeds" "$tmp/ds" "$corpus" >/dev/null
du -ab "$corpus" | sort -k2
