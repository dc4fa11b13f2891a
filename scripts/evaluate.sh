#!/usr/bin/env bash
# Regenerates docs/evaluation.md: simulates the three scenarios with the paper's sensors, runs
# dogm_eval in both modes on each, and writes Tables I and II beside the paper's numbers.
#
#   scripts/evaluate.sh [OUT_DIR]        (default out/evaluation; binaries from $RDOGM_BIN or build/bin)
#   SEED=1 DOC=docs/evaluation.md scripts/evaluate.sh
#   SEEDS="1 2 3" scripts/evaluate.sh   (default: the crossing scenarios are also run with these
#                                        seeds, simulation and filter, for a mean Table I; SEEDS=
#                                        "" leaves it out)
#   ASSEMBLE_ONLY=1 scripts/evaluate.sh OUT_DIR   (rewrite the document from existing runs)
#   MATRIX_SEEDS="21 22 23" scripts/evaluate.sh   (default: the scenario matrix, scripts/matrix.sh, every
#                                        scenario x sensor set x mode on these validation seeds, into
#                                        OUT_DIR/matrix; MATRIX_SEEDS="" leaves it out; RESUME=1 keeps
#                                        the matrix runs already there)
#   MATRIX_MODELS="outline scattering" scripts/evaluate.sh   (default: the matrix under both dogm_sim
#                                        radar models, matrix.sh's MODELS; columns SET@scattering)
#                                        The ablation runs there too: each of the paper's
#                                        modifications off in turn (configs written to
#                                        OUT_DIR/matrix/ablation/), paper sensors, every scenario
#   NUSCENES=ROOT NUSCENES_SCENE=NAME scripts/evaluate.sh   (the real scene, both modes; default
#                                        ../shared/data/nuscenes-scene-0916, scene-0916; left out
#                                        where the folder is absent)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${RDOGM_BIN:-$here/build/bin}"
out="${1:-$here/out/evaluation}"
seed="${SEED:-1}"
seeds="${SEEDS-1 2 3}"
doc="${DOC:-$here/docs/evaluation.md}"
for exe in dogm_sim dogm_eval; do
  [[ -x "$bin/$exe" ]] || { echo "evaluate.sh: $bin/$exe not found (build first, or set RDOGM_BIN)" >&2; exit 2; }
done
command -v python3 >/dev/null || { echo "evaluate.sh: python3 is needed to assemble the document" >&2; exit 2; }
mkdir -p "$out"
scenarios=(crossing_vehicle crossing_pedestrian urban)
modes=(hsbof_rs radar_centric)
for s in "${scenarios[@]}"; do
  [[ -n "${ASSEMBLE_ONLY:-}" ]] && break
  "$bin/dogm_sim" --scenario "$s" --sensors paper --seed "$seed" --out "$out/data_$s" >/dev/null
  for m in "${modes[@]}"; do
    extra=()
    [[ $m == radar_centric ]] && extra=(--compare "$out/${s}_hsbof_rs/metrics.json" --render --render-every 100 --render-crop 35)
    echo "evaluate.sh: $s / $m" >&2
    "$bin/dogm_eval" --dataset "$out/data_$s" --mode "$m" --seed "$seed" --out "$out/${s}_$m" --quiet \
      --details "${extra[@]}"
  done
done
for sd in $seeds; do  # Table I over several seeds (crossing scenarios only: seconds per run)
  [[ -n "${ASSEMBLE_ONLY:-}" ]] && break
  mkdir -p "$out/seeds"
  for s in "${scenarios[@]:0:2}"; do
    if [[ $sd == "$seed" ]]; then  # the main runs above are this seed
      for m in "${modes[@]}"; do ln -sfn "../${s}_$m" "$out/seeds/${s}_${m}_$sd"; done
      continue
    fi
    "$bin/dogm_sim" --scenario "$s" --sensors paper --seed "$sd" --out "$out/seeds/data_${s}_$sd" >/dev/null
    for m in "${modes[@]}"; do
      echo "evaluate.sh: $s / $m / seed $sd" >&2
      "$bin/dogm_eval" --dataset "$out/seeds/data_${s}_$sd" --mode "$m" --seed "$sd" \
        --out "$out/seeds/${s}_${m}_$sd" --quiet
    done
  done
done
nus="${NUSCENES:-$here/../shared/data/nuscenes-scene-0916}"
nus_scene="${NUSCENES_SCENE:-scene-0916}"
if [[ -d "$nus" ]]; then
  for m in "${modes[@]}"; do
    [[ -n "${ASSEMBLE_ONLY:-}" ]] && break
    echo "evaluate.sh: nuScenes $nus_scene / $m" >&2
    "$bin/dogm_eval" --dataset "$nus" --scene "$nus_scene" --mode "$m" --seed "$seed" \
      --out "$out/nuscenes_$m" --quiet --details --render --render-every 25 --render-crop 40
  done
  # The same with the moving attribute alone as ground truth (standing_speed_mps 0: a box labelled
  # moving counts even where it stands).
  nus_cfg="${RDOGM_CONFIG_DIR:-$here/config}/nuscenes_reader.yaml"
  if [[ -z "${ASSEMBLE_ONLY:-}" ]]; then
    sed 's/^standing_speed_mps:.*/standing_speed_mps: 0/' "$nus_cfg" >"$out/nuscenes_reader_attribute.yaml"
    echo "evaluate.sh: nuScenes $nus_scene / radar_centric, moving attribute alone" >&2
    "$bin/dogm_eval" --dataset "$nus" --scene "$nus_scene" --mode radar_centric --seed "$seed" \
      --nuscenes-config "$out/nuscenes_reader_attribute.yaml" --out "$out/nuscenes_radar_centric_attribute" \
      --quiet --details
  fi
else
  echo "evaluate.sh: $nus not found: the nuScenes section is left out" >&2
  nus=""
fi
mseeds="${MATRIX_SEEDS-21 22 23}"
mmodels="${MATRIX_MODELS:-outline scattering}"
matrix=""
if [[ -n "$mseeds" ]]; then
  echo "evaluate.sh: scenario matrix, seeds $mseeds" >&2
  SEEDS="$mseeds" MODELS="$mmodels" RDOGM_BIN="$bin" bash "$here/scripts/matrix.sh" "$out/matrix" >/dev/null
  matrix="$out/matrix/matrix.md"
  # The ablation: the shipped radar-centric config with one modification off (its switch in
  # `modifications:`), evaluated as written (no --mode); the full filter's rows are the matrix's.
  abl="$out/matrix/ablation"
  mkdir -p "$abl"
  variants=""
  for spec in "no_radar_fov_ism:ism: radar_fov:ism: ray_cast" \
              "no_measurement_correction:measurement_correction: true:measurement_correction: false" \
              "no_radar_dynablox:false_static_detection: true:false_static_detection: false" \
              "no_range_rate_births:range_rate_particle_sampling: true:range_rate_particle_sampling: false"; do
    IFS=: read -r name from_k from_v to_k to_v <<<"$spec"
    sed "s/^  $from_k:$from_v /  $to_k:$to_v /" "${RDOGM_CONFIG_DIR:-$here/config}/dogm.yaml" >"$abl/$name.yaml"
    grep -q "^  $to_k:$to_v " "$abl/$name.yaml" || { echo "evaluate.sh: config/dogm.yaml has no line '  $from_k:$from_v'" >&2; exit 2; }
    variants="$variants $name=$abl/$name.yaml"
  done
  echo "evaluate.sh: ablation, seeds $mseeds" >&2
  SEEDS="$mseeds" SENSORS=paper MODES=radar_centric VARIANTS="$variants" TABLE=ablation.md RESUME=1 \
    RDOGM_BIN="$bin" bash "$here/scripts/matrix.sh" "$out/matrix" >/dev/null
fi
rev="$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
dirty="$(git -C "$here" status --porcelain -- components/dogm config 2>/dev/null | head -c1 | wc -c)"
standing="$(sed -n 's/^standing_speed_mps: *\([0-9.]*\).*/\1/p' "${RDOGM_CONFIG_DIR:-$here/config}/nuscenes_reader.yaml")"
python3 - "$out" "$doc" "$rev" "$dirty" "$seed" "$seeds" "$nus" "$nus_scene" "$here" "$matrix" "$mseeds" "${standing:-0}" <<'PY'
import json, sys, os, datetime, math
out, doc, rev, dirty, seed, seeds, nus, nus_scene, here, matrix, mseeds, standing = sys.argv[1:13]
standing = float(standing)
mseeds = mseeds.split()
seeds = seeds.split()
S = ["crossing_vehicle", "crossing_pedestrian", "urban"]
M = ["hsbof_rs", "radar_centric"]
C = ["car", "large_vehicle", "two_wheeler", "pedestrian", "pedestrian_group"]
def load(s, m, f): return json.load(open(os.path.join(out, f"{s}_{m}", f)))
met = {(s, m): load(s, m, "metrics.json") for s in S for m in M}
dia = {(s, m): load(s, m, "diagnostics.json") for s in S for m in M}
label = {"hsbof_rs": "HSBOF-RS", "radar_centric": "Ours (radar-centric)"}
paper1 = {"crossing_vehicle": {"hsbof_rs": (1.3, 2.3, 61.0, 12.0, 1164), "radar_centric": (1.2, 0.5, 97.0, 74.0, 1889)},
          "crossing_pedestrian": {"hsbof_rs": (0.67, 3.02, 3.2, 1.0, 2145), "radar_centric": (1.0, 0.14, 83.0, 36.0, 7362)}}
paper2 = {"hsbof_rs": [30.1, 24.9, 10.7, 5.1, 7.3, 15.6], "radar_centric": [38.7, 24.1, 35.7, 30.6, 34.5, 32.7]}
paperR = [47.3, 32.2, 47.7, 39.9, 45.0, 42.4]; paperP = [16.4, 5.4, 27.6, 14.1, 17.0, 16.1]
L = []
w = L.append
w("# Evaluation: paper Tables I and II on the simulated scenarios\n")
w(f"Generated by `scripts/evaluate.sh` (code {rev}{' + uncommitted changes in components/dogm or config' if dirty != '0' else ''}, "
  f"seed {seed}, {datetime.date.today().isoformat()}). Data: `dogm_sim --sensors paper` (front UMRR-11 + four corner "
  "UMRR-96, docs/simulator.md); ground truth: the simulator's exact `objects_gt.csv` (centre = box centre), "
  "counted when the track has a labelled detection in the last 0.5 s and its centre is inside the 100 m × 100 m "
  "grid around the ego. A frame is one radar scan; objects are extracted after every scan. Definitions: "
  "docs/evaluation_metrics.md; object extraction: docs/objects.md. Per-run outputs (metrics.json, report.md, "
  "objects.csv, diagnostics.json, frames/*.png) are in the output directory of the script.\n")
w("## Table I — crossing scenarios (ours: simulation; paper: recorded scenarios)\n")
w("| scenario | method | Δx (m) | Δv (m/s) | recall (%) | precision (%) | N.P. | paper Δx | paper Δv | paper recall | paper precision | paper N.P. |")
w("|---|---|---|---|---|---|---|---|---|---|---|---|")
for s in S[:2]:
    for m in M:
        t = met[(s, m)]["table1"]; p = paper1[s][m]
        w(f"| {s} | {label[m]} | {t['dx_m']:.2f} | {t['dv_mps']:.2f} | {100*t['recall']:.1f} | {100*t['precision']:.1f} | "
          f"{t['mean_particles']:.0f} | {p[0]} | {p[1]} | {p[2]} | {p[3]} | {p[4]} |")
if seeds:
    w(f"\nTable I over seeds {', '.join(seeds)} (simulation and filter seed; mean, and min–max over the seeds). "
      "Single-seed numbers move by a few points, so this is the table to compare settings with:\n")
    w("| scenario | method | Δx (m) | Δv (m/s) | recall (%) | precision (%) | N.P. |")
    w("|---|---|---|---|---|---|---|")
    for s in S[:2]:
        for m in M:
            ts = [json.load(open(os.path.join(out, "seeds", f"{s}_{m}_{sd}", "metrics.json")))["table1"] for sd in seeds]
            def cell(k, scale=1.0, fmt=".2f"):
                v = [scale * t[k] for t in ts]
                return f"{sum(v)/len(v):{fmt}} ({min(v):{fmt}}–{max(v):{fmt}})"
            w(f"| {s} | {label[m]} | {cell('dx_m')} | {cell('dv_mps')} | {cell('recall', 100, '.1f')} | "
              f"{cell('precision', 100, '.1f')} | {cell('mean_particles', 1, '.0f')} |")
w("\nTable I of the urban run (all classes, class-agnostic):\n")
w("| method | Δx (m) | Δv (m/s) | recall (%) | precision (%) | N.P. |")
w("|---|---|---|---|---|---|")
for m in M:
    t = met[("urban", m)]["table1"]
    w(f"| {label[m]} | {t['dx_m']:.2f} | {t['dv_mps']:.2f} | {100*t['recall']:.1f} | {100*t['precision']:.1f} | {t['mean_particles']:.0f} |")
w("\n## Table II — urban scenario (ours: simulation; paper: RadarScenes validation)\n")
w("nuScenes centre-distance AP (mean over 0.5/1/2/4 m), recall and precision at 2 m with all predictions kept; "
  "`all` pooled over classes, `mean` = mean over the five classes (the paper's overall column).\n")
w("| method | AP car | AP large | AP tw | AP ped | AP grp | mAP |")
w("|---|---|---|---|---|---|---|")
for m in M:
    t = met[("urban", m)]["table2"]
    w(f"| {label[m]} (sim) | " + " | ".join(f"{100*t['ap'][c]:.1f}" for c in C) + f" | {100*t['map']:.1f} |")
for m in M:
    w(f"| {label[m]} (paper) | " + " | ".join(f"{v}" for v in paper2[m]) + " |")
for name, key, paper in (("Recall", "recall", paperR), ("Precision", "precision", paperP)):
    w(f"\n| {name} | car | large | tw | ped | grp | all (pooled) | mean |")
    w("|---|---|---|---|---|---|---|---|")
    for m in M:
        t = met[("urban", m)]["table2"][key]
        w(f"| {label[m]} (sim) | " + " | ".join(f"{100*t[c]:.1f}" for c in C) + f" | {100*t['all']:.1f} | {100*sum(t[c] for c in C)/5:.1f} |")
    w(f"| Ours (paper) | " + " | ".join(f"{v}" for v in paper[:5]) + f" | – | {paper[5]} |")
w("\n## Where the false positives come from (unmatched predictions of Table I)\n")
w("fragment = within 6 m of a ground-truth object that another prediction already matched; near = within 6 m of "
  "an unmatched ground truth (centre error ≥ 2 m); false dynamic = no ground truth within 6 m (static structure or "
  "clutter whose cells became dynamic). Class = share of Table I matches with the right class. The cycle times are "
  "wall times of this evaluation run (cycle + object extraction), disturbed by whatever else the machine runs; "
  "docs/performance.md has the benchmark numbers.\n")
w("| scenario | method | predictions | unmatched | fragments | near | false dynamic | class correct | clusters/frame | particles clustered/frame | extraction median (ms) | cycle median / p99 (ms) |")
w("|---|---|---|---|---|---|---|---|---|---|---|---|")
for s in S:
    for m in M:
        d = dia[(s, m)]; t = met[(s, m)]
        npred = d["matched"] + d["unmatched_predictions"]
        cc = f"{100*d['matched_class_correct']/d['matched']:.1f} %" if d["matched"] else "–"
        w(f"| {s} | {label[m]} | {npred} | {d['unmatched_predictions']} | {d['fragments']} | {d['near_unmatched_gt']} | "
          f"{d['false_dynamic']} | {cc} | {d['mean_clusters']:.1f} | {d['mean_clustered_particles']:.0f} | "
          f"{d['extract_median_ms']:.1f} | {t['timing_ms']['cycle_median']:.1f} / {t['timing_ms']['cycle_p99']:.1f} |")
w("\n## Class rule: confusion on the urban run (radar-centric, Table I matches)\n")
w("Rows: ground-truth class; columns: predicted class (docs/objects.md has the rule).\n")
w("| gt \\ pred | " + " | ".join(C) + " | recall of class |")
w("|---|" + "---|" * (len(C) + 1))
conf = dia[("urban", "radar_centric")]["confusion_gt_by_pred"]
for g in C:
    row = [conf[g][p] for p in C]; n = sum(row)
    w(f"| {g} | " + " | ".join(str(v) for v in row) + f" | {100*conf[g][g]/n:.1f} % |" if n else f"| {g} | " + " | ".join(str(v) for v in row) + " | – |")
w("")
cv, cp, ur = met[("crossing_vehicle", "radar_centric")], met[("crossing_pedestrian", "radar_centric")], met[("urban", "radar_centric")]
dcv, dcp, dur = dia[("crossing_vehicle", "radar_centric")], dia[("crossing_pedestrian", "radar_centric")], dia[("urban", "radar_centric")]
def share(d, k): return 100.0 * d[k] / d["unmatched_predictions"] if d["unmatched_predictions"] else 0.0
w("## What limits the numbers\n")
import csv
def ped_misses():
    # Frames whose pedestrian had no prediction within 2 m, split by track time and by why.
    d = os.path.join(out, "crossing_pedestrian_radar_centric")
    gt = list(csv.DictReader(open(os.path.join(d, "gt_details.csv"))))
    fr = {r["timestamp_us"]: r for r in csv.DictReader(open(os.path.join(d, "frame_details.csv")))}
    if not gt: return 0, 0, 0, 0, 0
    t0 = min(int(r["timestamp_us"]) for r in gt)
    first = sum(1 for r in gt if int(r["timestamp_us"]) - t0 < 1_000_000)
    miss = [r for r in gt if float(r["nearest_pred_m"]) > 2.0]
    early = sum(1 for r in miss if int(r["timestamp_us"]) - t0 < 1_000_000)
    late = [r for r in miss if int(r["timestamp_us"]) - t0 >= 1_000_000]
    dropped = sum(1 for r in late if int(fr[r["timestamp_us"]]["dropped_incoherent"]) > 0)
    return len(gt), first, early, dropped, len(late) - dropped
n_gt, n_first, n_early, n_dropped, n_other = ped_misses()
w(f"- **Precision: false dynamic cells and fragments.** Of the unmatched predictions, {share(dcv,'false_dynamic'):.0f} % "
  f"(crossing vehicle), {share(dcp,'false_dynamic'):.0f} % (crossing pedestrian) and {share(dur,'false_dynamic'):.0f} % (urban) have no "
  f"ground truth within 6 m; fragments are {share(dcv,'fragments'):.0f} / {share(dcp,'fragments'):.0f} / {share(dur,'fragments'):.0f} %. "
  "Four rules keep false dynamic cells on static structure down (docs/algorithm.md, choices 6, 9 and 17). "
  "Particles that stray into a static cell (smear, births with wrong velocities) turn it dynamic through eq. 17 "
  "only by their share of its occupied mass: as printed, a few of them move 90 % of a parked car's static mass to "
  "dynamic per 0.1 s. "
  "Radar-Dynablox converts a static cell only after T_free 12 observations of free space at confidence 0.95: "
  "wall-edge cells flicker between free and static (the footprint's near edge moves with the range noise), and "
  "with T_free 4 observations and `free_confidence` 0.8 (occupied hold off) 243 false dynamic cells per "
  "frame lie on static structure in the standing-pedestrian scene and the crossing car has 831 unmatched "
  "predictions, about four times as many as with 12 at 0.95. The occupied hold lets ends of parked cars and "
  "walls next to the moving ego be converted (held misses do not break their free runs); the neighbour rule of "
  "Dynablox (a cell static for 0.5 s clears the free history within 1 m) removes most of them: false "
  "dynamic objects per run, three seeds, 386 → 96 (car) and 430 → 87 (pedestrian) with the rule off → on. What "
  "is left on the crossing car is mostly particle smear around and behind the car (random velocities, clusters "
  "16–40 m long); the cluster filter on velocity spread / speed (docs/objects.md step 4) drops most of it, and "
  "only dynamic cells within 1 m of a cell measured occupied in the last 0.3 s are clustered (docs/objects.md "
  "step 1), which keeps the smear in unobserved space out of the clusters. The patches that still pass live for "
  "less than two seconds: a track that the radar never saw move (no detection with |range rate| ≥ 0.5 m/s in "
  "its cluster) is reported only once the place where it was 2 s ago is no longer measured occupied (the "
  "vacated proof, docs/objects.md step 6; its effect over the scenario matrix is there).")
w(f"- **Crossing pedestrian** is found: recall {100*cp['table1']['recall']:.1f} % at precision "
  f"{100*cp['table1']['precision']:.1f} %, Δv {cp['table1']['dv_mps']:.2f} m/s (targets ≥ 85 %, ≥ 60 %, ≤ 0.3 m/s; the paper "
  "83 %, 36 %, 0.14). Five radars at 20 Hz measure a cell ~100 times a second and a pedestrian gives about "
  "one detection per scan and radar; without the occupied hold every scan that misses it marks its cells free "
  "with mass ≈ 1 against ≈ 0.17 occupied per hit (eqs. 6, 7, 12), the misses erase it and its recall is 0. The "
  "occupied hold (`state.occupied_hold_s` 0.2 s, docs/algorithm.md 6) stops that; `filter.min_mean_p_dynamic` "
  "0.50 keeps its small clusters (mean P(dyn) 0.50–0.70), and the coherence test judges only particles that "
  "survived 0.5 s (docs/objects.md step 4: the spread of newborn particles is the birth prior's and, judged, "
  "drops it in 1 of 4 frames). "
  f"Of its {n_gt} ground-truth frames {n_gt - round(cp['table1']['recall'] * n_gt)} are missed: "
  f"{n_early} of the {n_first} frames of the first second of its track (its cells need ≈ 0.6 s of hits to turn dynamic "
  "from free, then births and the 0.3 s motion proof), "
  f"{n_dropped} later ones whose cluster failed a cluster filter (coherence, mass or mean P(dyn)), {n_other} others "
  "(no cluster, or a track re-opened and not yet proven). Δv: the radial component is measured, the tangential one "
  "(most of a crossing pedestrian's motion) only by the particles that survive; the object's velocity is the mean of "
  "the particles at least `velocity.min_particle_age_s` 0.5 s old (the mean over all particles gives 0.38 m/s "
  "against 0.22 m/s, three seeds, docs/objects.md step 3).")
w(f"- **Crossing vehicle** reaches recall {100*cv['table1']['recall']:.1f} % (target 95 %), precision "
  f"{100*cv['table1']['precision']:.1f} % (target 80 %), Δx {cv['table1']['dx_m']:.2f} m, Δv {cv['table1']['dv_mps']:.2f} m/s, "
  f"{cv['table1']['mean_particles']:.0f} particles. Recall is lost at the start of each track: the motion proof "
  "(reporting unproven tracks, `report_unproven: true`, gives recall ≈ 97 % at ≈ 63 % precision with the "
  "occupied hold off) and the time its cells need to turn dynamic and hold particles. With the paper's uniform "
  "tangential births a young track's velocity is only the radial part (tangential draws uniform over ±30 m/s, "
  "untested; a 0.2 s proof then gives recall 0.92 at Δv 0.62 m/s). Three quarters of the births take the "
  "tangential velocity of a least-squares fit of the scan's neighbouring range rates (docs/algorithm.md 11: "
  "v_r = u · v over azimuths), so young tracks are close enough for a 0.3 s proof; only cells near recent "
  "occupied measurements are clustered; and a young track is proven earlier by the radar's own evidence, 0.12 s "
  "of frames whose cluster held a detection with |v_r| ≥ 1 m/s (docs/objects.md step 6). Over several seeds "
  "and sensor sets: the seed table above and the scenario matrix below. "
  "Still missed: the first ≈ 0.3 s of every track (cells turning dynamic, births, the Doppler proof), and in "
  "some seeds a track re-opened later (a new track is unproven again). Single-seed results move by a few "
  "points with bit-level changes of the arithmetic (see the three-seed table), so differences below ≈ 0.05 are not "
  "evidence. Its cluster is 5–25 m long: particles with wrong velocities smear it along the track "
  "(`particles.velocity_noise_mps_per_sqrt_s` 1.0 and births with random tangential velocity), which is also why "
  "`filter.max_length_m` must stay large (20 m: recall 0.87 → 0.69).")
hs_cv = met[("crossing_vehicle", "hsbof_rs")]["table1"]
hs_cp = met[("crossing_pedestrian", "hsbof_rs")]["table1"]
w(f"- **HSBOF-RS** (the published method as read in docs/algorithm.md, section HSBOF-RS; the same objects config): "
  f"crossing car recall {100*hs_cv['recall']:.1f} % (paper 61 %), precision {100*hs_cv['precision']:.1f} % (12 %), "
  f"Δv {hs_cv['dv_mps']:.2f} m/s (2.3), {hs_cv['mean_particles']:.0f} particles (1164); crossing pedestrian recall "
  f"{100*hs_cp['recall']:.1f} % (3.2 %), precision {100*hs_cp['precision']:.1f} % (1.0 %). Its particles are born with "
  "velocities uniform over the 30 m/s disc and converge on an object only where the rays of the ray-cast ISM observe "
  "the space around it; elsewhere particles with wrong velocities keep their weight and fly on, which gives scattered "
  "clusters and the large Δv. Most of those clusters live for less than two seconds and their cells stay "
  "occupied, so the vacated proof of the shared object extraction holds them back (docs/objects.md step 6; with "
  "it off, crossing car precision 29.9 % on this seed, 36.1 % over the three seeds): that, not the filter, is why "
  "its precision is far above the paper's 12 %. Where the car's range rate vanishes mid-crossing, eqs. 8–9 make its "
  "cells static (the paper's Fig. 5); only particles carry dynamic mass into them.")
ur2 = ur["table2"]
low = [c for c in C if ur2["recall"][c] < 0.1 or ur2["precision"][c] < 0.1]
w("- **Urban / Table II**: AP is low because recall and precision are low — nuScenes AP counts only the part of the "
  "precision/recall curve above 10 % of each, so a class that never gets there scores 0 (here: "
  + ", ".join(f"{c} recall {100*ur2['recall'][c]:.1f} % / precision {100*ur2['precision'][c]:.1f} %" for c in low)
  + ") — and because classes are confused (table above): slow objects are told apart by speed, but car / large "
  "vehicle / two-wheeler extents from radar clusters overlap.")
def nuscenes_section():
    # The real scene: per-track matches, predictions on parked vehicles, precision without the
    # predictions on moving objects that have no radar points in the window.
    vdir = next(os.path.join(nus, d) for d in sorted(os.listdir(nus))
                if os.path.isfile(os.path.join(nus, d, "scene.json")))
    tab = lambda n: json.load(open(os.path.join(vdir, n + ".json")))
    scene = next(r for r in tab("scene") if r["name"] == nus_scene)
    stime = {r["token"]: r["timestamp"] for r in tab("sample") if r["scene_token"] == scene["token"]}
    cat = {r["token"]: r["name"] for r in tab("category")}
    att = {r["token"]: r["name"] for r in tab("attribute")}
    icat = {r["token"]: cat[r["category_token"]] for r in tab("instance")}
    boxes = {}  # instance -> [(t, x, y, w, l, yaw, attributes)]
    for a in tab("sample_annotation"):
        if a["sample_token"] not in stime: continue
        q = a["rotation"]; yaw = math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))
        boxes.setdefault(a["instance_token"], []).append(
            (stime[a["sample_token"]], a["translation"][0], a["translation"][1], a["size"][0], a["size"][1], yaw,
             {att[t] for t in a["attribute_tokens"]}))
    for v in boxes.values(): v.sort(key=lambda b: b[0])
    def speed(v, k):  # centre speed to the neighbouring annotations (the reader's rule)
        a, b = v[max(k - 1, 0)], v[min(k + 1, len(v) - 1)]
        return math.hypot(b[1] - a[1], b[2] - a[2]) / ((b[0] - a[0]) * 1e-6) if b[0] > a[0] else 0.0
    def box_at(v, t):  # nearest annotation in time (parked boxes do not move; moving ones: 0.25 s at most)
        return min(v, key=lambda b: abs(b[0] - t))
    def inside(b, x, y, margin):
        dx, dy = x - b[1], y - b[2]; c, s_ = math.cos(b[5]), math.sin(b[5])
        return abs(c * dx + s_ * dy) <= b[4] / 2 + margin and abs(-s_ * dx + c * dy) <= b[3] / 2 + margin
    parked = {i: v for i, v in boxes.items() if icat[i].startswith("vehicle.") and
              any(a in ("vehicle.parked", "cycle.without_rider") for b in v for a in b[6])}
    def moving_boxes(min_speed):  # instance -> its annotations that move (by attribute and speed)
        mv = {}
        for i, v in boxes.items():
            keep = [b for k, b in enumerate(v) if any(a in ("vehicle.moving", "pedestrian.moving", "cycle.with_rider")
                                                      for a in b[6]) and (len(v) < 2 or speed(v, k) >= min_speed)]
            if keep: mv[i] = keep
        return mv
    w(f"\n## Real radar: nuScenes {nus_scene} (one 20 s scene, key frames only)\n")
    w(f"`dogm_eval --dataset {os.path.relpath(nus, here)} --scene {nus_scene}` "
      "with the shipped config: five Continental ARS 408-21 radars, each at about 2 Hz (the sweeps are not in the "
      "shared copy), 205 scans, the devkit's point filter. Ground truth: the moving boxes through their radar "
      "points (docs/nuscenes_io.md), centred on the mean of the object's points in the 0.5 s window, counted in a "
      "frame when the object has points in that window and is inside the grid; a box labelled moving whose centre "
      f"moves slower than {standing:g} m/s stands and is static (`standing_speed_mps`; the last row takes the "
      "attribute alone, as nuScenes labels it); 2 m gate. This is one real scene at 2 Hz, not a replication of the paper's tables. "
      "Columns beyond Table I: the share of predictions within 2 m of a counted object among those not lying on "
      "a moving object without points in the window (its box grown by 1 m), and the share of frames with a "
      "prediction on a parked vehicle (its box grown by 0.5 m).\n")
    w("| method | frames | recall (%) | precision (%) | precision, moving objects without points not counted (%) | frames with a prediction on a parked vehicle (%) | Δx (m) | Δv (m/s) | N.P. |")
    w("|---|---|---|---|---|---|---|---|---|")
    per_track = {}
    near = {}  # mode -> mean dynamic cells / particles within 1 m of the most seen track's centre
    runs = [(m, f"nuscenes_{m}", label[m], standing) for m in M]
    if standing > 0 and os.path.isfile(os.path.join(out, "nuscenes_radar_centric_attribute", "metrics.json")):
        runs.append(("", "nuscenes_radar_centric_attribute",
                     label["radar_centric"] + ", ground truth by the moving attribute alone", 0.0))
    for m, run_dir, run_label, min_speed in runs:
        d = os.path.join(out, run_dir)
        moving = moving_boxes(min_speed)
        met_n = json.load(open(os.path.join(d, "metrics.json")))
        t = met_n["table1"]
        preds = list(csv.DictReader(open(os.path.join(d, "objects.csv"))))
        gts = list(csv.DictReader(open(os.path.join(d, "gt_details.csv"))))
        gt_at = {}
        for g in gts: gt_at.setdefault(g["timestamp_us"], []).append((float(g["x"]), float(g["y"])))
        near_gt = lambda p: any(math.hypot(float(p["x_seq"]) - x, float(p["y_seq"]) - y) < 2.0
                                for x, y in gt_at.get(p["timestamp_us"], []))
        matched = sum(1 for p in preds if near_gt(p))
        def lies_on_moving(p):  # a moving annotation within 0.3 s (annotations are 0.5 s apart)
            t_us = int(p["timestamp_us"])
            for v in moving.values():
                b = box_at(v, t_us)
                if abs(b[0] - t_us) <= 300000 and inside(b, float(p["x_seq"]), float(p["y_seq"]), 1.0): return True
            return False
        on_moving = sum(1 for p in preds if not near_gt(p) and lies_on_moving(p))
        prec2 = matched / (len(preds) - on_moving) if len(preds) > on_moving else 0.0
        frames_parked = len({p["timestamp_us"] for p in preds if any(
            inside(box_at(v, int(p["timestamp_us"])), float(p["x_seq"]), float(p["y_seq"]), 0.5) for v in parked.values())})
        w(f"| {run_label} | {met_n['frames']} | {100*t['recall']:.1f} | {100*t['precision']:.1f} | {100*prec2:.1f} | "
          f"{100*frames_parked/met_n['frames']:.1f} | {t['dx_m']:.2f} | {t['dv_mps']:.2f} | {t['mean_particles']:.0f} |")
        if m not in M: continue
        top = max({g["track_id"] for g in gts}, key=lambda k: sum(g["track_id"] == k for g in gts)) if gts else ""
        tg = [g for g in gts if g["track_id"] == top]
        if tg:
            pred_at = {}
            for p in preds: pred_at.setdefault(p["timestamp_us"], []).append((float(p["x_seq"]), float(p["y_seq"])))
            around = [sum(math.hypot(x - float(g["x"]), y - float(g["y"])) < 8.0 for x, y in pred_at.get(g["timestamp_us"], []))
                      for g in tg]
            seen = [a for a in around if a > 0]
            # Frames by the box's speed (nearest annotation, speed to its neighbours): fast / slow.
            v = boxes.get(top, [])
            def box_speed(t_us):
                if not v: return 0.0
                k = min(range(len(v)), key=lambda j: abs(v[j][0] - t_us))
                return speed(v, k)
            by_speed = {}
            for g in tg:
                e = by_speed.setdefault(box_speed(int(g["timestamp_us"])) >= 3.0, [0, 0, 0])
                e[0] += 1
                e[1] += float(g["nearest_pred_m"]) < 2.0
            for g, a in zip(tg, around):
                if a == 0: by_speed[box_speed(int(g["timestamp_us"])) >= 3.0][2] += 1
            near[m] = (icat.get(top, ""), sum(int(g["dynamic_cells_1m"]) for g in tg) / len(tg),
                       sum(int(g["cells_1m"]) for g in tg) / len(tg), sum(int(g["particles_1m"]) for g in tg) / len(tg),
                       sum(float(g["nearest_pred_m"]) < 4.0 for g in tg), len(tg),
                       len(around) - len(seen), sum(seen) / len(seen) if seen else 0.0, by_speed)
        for r in gts:
            e = per_track.setdefault(r["track_id"], {"class": r["class"], "frames": 0})
            e["frames"] += 1 if m == M[0] else 0
            e[m] = e.get(m, 0) + (float(r["nearest_pred_m"]) < 2.0)
    w("\nPer moving track (frames with radar points in the window; frames matched within 2 m):\n")
    w("| track (instance) | category | frames with points | " + " | ".join(f"matched, {label[m]}" for m in M) + " |")
    w("|---|---|---|" + "---|" * len(M))
    for tid, e in sorted(per_track.items(), key=lambda kv: -kv[1]["frames"]):
        w(f"| {tid[:8]} | {icat.get(tid, e['class'])} | {e['frames']} | " +
          " | ".join(f"{e.get(m, 0)} ({100*e.get(m, 0)/e['frames']:.0f} %)" for m in M) + " |")
    if "radar_centric" in near:
        c, dyn, cells, parts, within4, nframes, unseen, around, by_speed = near["radar_centric"]
        fast, slow = by_speed.get(True, [0, 0, 0]), by_speed.get(False, [0, 0, 0])
        w(f"\nWhat limits it (radar-centric): around the centre of the most seen object ({c}) the grid holds on "
          f"average {dyn:.1f} dynamic of {cells:.0f} cells within 1 m and {parts:.1f} particles. "
          f"A prediction within 4 m of that centre in {within4} of its {nframes} frames (within the 2 m gate: the "
          f"count above); none within 8 m in {unseen} frames, {around:.1f} predictions within 8 m on average in the "
          f"others. While its box moves at 3 m/s or faster it is matched in {fast[1]} of {fast[0]} frames ({fast[2]} "
          f"without a prediction within 8 m); slower{' (pulling in to its stop)' if 'bus' in c else ''} in {slow[1]} of {slow[0]} "
          f"({slow[2]} without one; dogm_eval --details: frame_details.csv counts clusters in those frames dropped as "
          "unproven new tracks or as incoherent, which of them lie on the bus is not resolved there). " +
          ("The bus is 12 m long (scene-0916): its points lie on its front and side, the points' mean about 2.5 m ahead of its "
           "box centre (median), and at 2 Hz the objects on it are parts of its length (relative to the box centre "
           "the nearest object lies 4 m behind to 6 m ahead along its heading), so a part 2–4 m from the points' "
           "mean is common. " if "bus" in c else "") +
          "One detection puts at "
          "most f_d(0)·rcs' ≈ 0.4·rcs' occupied mass on a cell (eqs. 6, 12); at 13–20 Hz a moving object's cells "
          "are hit several times before it leaves them, at 2 Hz a bus at 5 m/s has moved 2.5 m before the same "
          "radar sees it again, into cells the radars saw free just before. The slow-radar rule "
          "(docs/algorithm.md 7: a 2 Hz scan counts as six scans of its evidence) is what makes the bus visible at "
          "all. The per-scan min–max RCS normalisation (eq. 11) weakens most real points: a scan's kept points span "
          "−4…20 dBsm (medians of the per-scan minimum and maximum), so the bus's 0–10 dBsm points get rcs' ≈ "
          "0.2–0.6 and the pedestrians' −4…0 dBsm points ≈ 0–0.2. The walking pedestrians also move mostly across "
          "the line of sight: the median |range rate| of their points is 0.05–0.55 m/s per track, at or below the "
          "0.5 m/s moving threshold.")
    w("\nRendered frames: `OUT_DIR/nuscenes_radar_centric/frames/` (every 25th scan, 40 m around the ego).")
if nus:
    nuscenes_section()
if matrix:
    w("\n## The scenario matrix (validation seeds, four sensor sets, two radar models)\n")
    w("`scripts/matrix.sh`: every shipped `dogm_sim` scenario (config/sim/*.yaml) with the paper's five radars "
      "(`paper`), RadarScenes' four radars at 13 Hz (`radarscenes`), five ARS 408-like radars at 13 Hz with "
      "nuScenes' mountings (`ars408`) and the same five at nuScenes' 2 Hz key frames (`ars408_keyframes`, the "
      "simulated counterpart of the real scene above), both modes, the shipped configs; simulation and filter seeds are validation "
      "seeds (parameters are chosen on seed 11). A column `SET@scattering` is the same set under the second radar "
      "model (`dogm_sim --radar-model scattering`: scattering centres over the outline and inside the body, "
      "Swerling I detection with aspect-dependent RCS, multipath ghosts mirrored at walls, clutter in clumps; "
      "docs/simulator.md); the plain `SET` columns are the outline model, on which the parameters were chosen. "
      "Class-agnostic Table I, 2 m gate, as above. A scenario's text "
      "(what moves, how fast, what stands around) is at the top of its YAML file.\n")
    w(open(matrix).read().rstrip("\n"))
    w("\nThe slow pedestrian (range rate below the 0.5 m/s threshold all along) and the pedestrian stepping out "
      "between parked cars are left to Radar-Dynablox (free space that turns occupied): it finds them with the "
      "paper's set, rarely with the 13 Hz sets, where the walker's clusters stay below the object filter's "
      "`filter.min_mass`; docs/algorithm.md choice 9 has the mechanism, the rules that let the walker through "
      "the neighbour rule and what a lower mass threshold costs elsewhere. In the stop-and-go scene "
      "the objects are ground truth only once they move; the cells they stood on were static, never free, so "
      "their range rate and the free road ahead of them are what turn them dynamic. The crossing pedestrian "
      "with the ARS 408 set is seen by the front radar only, "
      "about a third of the detections of the paper's set. HSBOF-RS is the published method as read in "
      "docs/algorithm.md (section HSBOF-RS), with the same objects config as the radar-centric filter. "
      "Under the scattering model recall holds or rises (more points per object) and precision falls where "
      "walls stand near movers: the mirror images of movers behind the walls move coherently with a Doppler "
      "of their own; docs/algorithm.md choice 23 has the measurement (the same seed without the simulated "
      "ghosts) and a multipath test (a mover at the ghost's mirror image across the wall) that gains "
      "precision under this model but is off: it also drops real movers, and the crossing scenes and urban "
      "lose a few points under the outline model.")
def ablation_section():
    mdir = os.path.join(out, "matrix")
    runs = sorted(n for n in os.listdir(mdir) if n.endswith("_paper_radar_centric_" + mseeds[0]))
    scen = [n[: -len("_paper_radar_centric_" + mseeds[0])] for n in runs]
    V = [("radar_centric", "full filter"), ("no_radar_fov_ism", "ray-cast ISM"),
         ("no_measurement_correction", "no eq. 14"), ("no_radar_dynablox", "no Radar-Dynablox"),
         ("no_range_rate_births", "no range-rate births / eq. 16")]
    def vals(sc, v, k):
        xs = []
        for sd in mseeds:
            p = os.path.join(mdir, f"{sc}_paper_{v}_{sd}", "metrics.json")
            if os.path.exists(p): xs.append(json.load(open(p))["table1"][k])
        return xs
    def fmt(xs):
        if not xs: return "–"
        m = sum(xs) / len(xs)
        return f"{m:.2f}" if len(xs) == 1 else f"{m:.2f} ({min(xs):.2f}–{max(xs):.2f})"
    w("\n## Ablation: each of the paper's modifications off in turn (paper sensors)\n")
    w("The shipped radar-centric config with one switch of `modifications:` changed, run as written "
      f"(`dogm_eval --config`, configs in `OUT_DIR/matrix/ablation/`), seeds {', '.join(mseeds)}; recall / precision, "
      "mean (min–max) over the seeds, Table I's 2 m gate. *Ray-cast ISM*: `ism: ray_cast` (free only on the rays to "
      "the detections, no implicit free space, no C_unk cells, constant evidence `ism.ray_cast_p_occ` / "
      "`ray_cast_p_free`); *no eq. 14*: `measurement_correction: false`; *no Radar-Dynablox*: "
      "`false_static_detection: false`; *no range-rate births / eq. 16*: `range_rate_particle_sampling: false` "
      "(births uniform over the 30 m/s disc, weights by the occupancy likelihood alone).\n")
    w("| scenario | " + " | ".join(t for _, t in V) + " |")
    w("|---|" + "---|" * len(V))
    for sc in scen:
        w(f"| {sc} | " + " | ".join(fmt(vals(sc, v, "recall")) + " / " + fmt(vals(sc, v, "precision")) for v, _ in V) + " |")
    w("\nWhat each removal changes against the full filter (mean over the seeds; changes of at least 0.05 listed, "
      "smaller ones are within the seed spread):\n")
    for v, t in V[1:]:
        lost, won = [], []
        for sc in scen:
            for k, kn in (("recall", "R"), ("precision", "P")):
                a, b = vals(sc, "radar_centric", k), vals(sc, v, k)
                if not a or not b: continue
                d = sum(b) / len(b) - sum(a) / len(a)
                if d <= -0.05: lost.append(f"{sc} {kn} {d:+.2f}")
                if d >= 0.05: won.append(f"{sc} {kn} {d:+.2f}")
        w(f"- **{t}**: " + ("costs " + ", ".join(lost) if lost else "costs nothing measurable here")
          + ("; gains " + ", ".join(won) if won else "") + ".")
if matrix and os.path.isdir(os.path.join(out, "matrix", "ablation")):
    ablation_section()
w("\n## Reproduce\n\n```\ncmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2 --target dogm_sim dogm_eval\nscripts/evaluate.sh out/evaluation\n```\n")
open(doc, "w").write("\n".join(L) + "\n")
print(f"evaluate.sh: wrote {doc}", file=sys.stderr)
PY
