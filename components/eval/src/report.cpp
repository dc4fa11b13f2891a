#include "rdogm/eval/report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "rdogm/eval/metrics_json.hpp"

namespace rdogm::eval {

namespace {

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) v = 0.0;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}
std::string pct(double fraction) { return fmt(100.0 * fraction, 1); }

std::string runLabel(const ReportRun& r) { return r.label.empty() ? r.metrics.mode : r.label; }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s.empty() ? "-" : s;
}

double classMean(const std::array<double, kNumObjectClasses>& a) {
  double s = 0.0;
  for (double v : a) s += v;
  return s / kNumObjectClasses;
}

}  // namespace

std::string renderReportMarkdown(const std::vector<ReportRun>& runs, const ReportContext& ctx) {
  std::ostringstream o;
  o << "# " << ctx.title << "\n\n";
  if (!ctx.dataset.empty()) o << "Dataset: `" << ctx.dataset << "`\n\n";

  o << "## Runs\n\n| run | mode | sequences | frames |"
    << (ctx.cycle_times ? " cycle median (ms) | cycle p99 (ms) |\n|---|---|---|---|---|---|\n"
                        : "\n|---|---|---|---|\n");
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    o << "| " << runLabel(r) << " | " << m.mode << " | " << joined(m.sequences) << " | " << m.frames
      << " |";
    if (ctx.cycle_times) {
      o << " " << fmt(m.timing_ms.cycle_median_ms, 2) << " | " << fmt(m.timing_ms.cycle_p99_ms, 2)
        << " |";
    }
    o << "\n";
  }

  o << "\n## Table I: tracking accuracy (class-agnostic)\n\n"
    << "| Method | Δx (m) | Δv (m/s) | recall (%) | precision (%) | N.P. |\n"
    << "|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const auto& t = r.metrics.table1;
    o << "| " << runLabel(r) << " | " << fmt(t.dx_m, 2) << " | " << fmt(t.dv_mps, 2) << " | "
      << pct(t.recall) << " | " << pct(t.precision) << " | " << fmt(t.mean_particles, 0) << " |\n";
  }
  bool have_counts = false;
  for (const auto& r : runs)
    have_counts |= (r.metrics.table1.num_gt + r.metrics.table1.num_predictions) > 0;
  if (have_counts) {
    o << "\nCounts: ";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const auto& t = runs[i].metrics.table1;
      o << (i ? "; " : "") << runLabel(runs[i]) << ": " << t.num_matched << " matched of "
        << t.num_gt << " ground-truth objects and " << t.num_predictions << " predictions";
    }
    o << ".\n";
  }

  o << "\nPaper (Table I, recorded scenarios, for reference):\n\n"
    << "| Scenario | Method | Δx (m) | Δv (m/s) | recall (%) | precision (%) | N.P. |\n"
    << "|---|---|---|---|---|---|---|\n"
    << "| crossing vehicle | HSBOF-RS | 1.3 | 2.3 | 61.0 | 12.0 | 1164 |\n"
    << "| crossing vehicle | Ours (paper) | 1.2 | 0.5 | 97.0 | 74.0 | 1889 |\n"
    << "| crossing pedestrian | HSBOF-RS | 0.67 | 3.02 | 3.2 | 1.0 | 2145 |\n"
    << "| crossing pedestrian | Ours (paper) | 1.0 | 0.14 | 83.0 | 36.0 | 7362 |\n";

  o << "\n## Table II: centre-distance AP (nuScenes), recall and precision per class\n\n"
    << "| Method | AP car | AP large | AP tw | AP ped | AP grp | mAP |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const auto& t = r.metrics.table2;
    o << "| " << runLabel(r);
    for (double v : t.ap) o << " | " << pct(v);
    o << " | " << pct(t.map) << " |\n";
  }
  o << "\n| Method | R car | R large | R tw | R ped | R grp | Recall (pooled) | Recall (class "
       "mean) |\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const auto& t = r.metrics.table2;
    o << "| " << runLabel(r);
    for (double v : t.recall) o << " | " << pct(v);
    o << " | " << pct(t.recall_all) << " | " << pct(classMean(t.recall)) << " |\n";
  }
  o << "\n| Method | P car | P large | P tw | P ped | P grp | Prec. (pooled) | Prec. (class mean) "
       "|\n"
    << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const auto& t = r.metrics.table2;
    o << "| " << runLabel(r);
    for (double v : t.precision) o << " | " << pct(v);
    o << " | " << pct(t.precision_all) << " | " << pct(classMean(t.precision)) << " |\n";
  }
  bool have_detail = false;
  for (const auto& r : runs) have_detail |= !r.metrics.table2.thresholds_m.empty();
  if (have_detail) {
    o << "\nAP per threshold (%):\n\n| Method | class | ";
    const auto& th = runs.front().metrics.table2.thresholds_m;
    for (double d : th) o << fmt(d, 1) << " m | ";
    o << "ground truth | predictions | TP at 2 m |\n|---|---|";
    for (std::size_t i = 0; i < th.size(); ++i) o << "---|";
    o << "---|---|---|\n";
    for (const auto& r : runs) {
      const auto& t = r.metrics.table2;
      if (t.thresholds_m.empty()) continue;
      for (int ci = 0; ci < kNumObjectClasses; ++ci) {
        o << "| " << runLabel(r) << " | " << objectClassName(static_cast<ObjectClass>(ci)) << " | ";
        for (double v : t.ap_per_threshold[ci]) o << pct(v) << " | ";
        o << t.num_gt[ci] << " | " << t.num_predictions[ci] << " | " << t.num_true_positives[ci]
          << " |\n";
      }
    }
  }

  o << "\nPaper (Table II, RadarScenes validation, for reference; HSBOF-RS and Ours are nuScenes "
       "mAP, the others the RadarScenes mAP of [31], [32]):\n\n"
    << "| Method | AP car | AP large | AP tw | AP ped | AP grp | mAP |\n"
    << "|---|---|---|---|---|---|---|\n"
    << "| HSBOF-RS | 30.1 | 24.9 | 10.7 | 5.1 | 7.3 | 15.6 |\n"
    << "| PointPillars [31] | 54.2 | 53.7 | 38.8 | 11.2 | 22.5 | 36.1 |\n"
    << "| YOLOv3 [31] | 70.2 | 61.9 | 57.4 | 34.4 | 55.7 | 55.9 |\n"
    << "| RadarGNN [32] | 72.0 | 70.1 | 66.6 | 34.0 | 58.3 | 60.2 |\n"
    << "| Ours (paper) | 38.7 | 24.1 | 35.7 | 30.6 | 34.5 | 32.7 |\n\n"
    << "| Method | R car | R large | R tw | R ped | R grp | Recall |\n"
    << "|---|---|---|---|---|---|---|\n"
    << "| Ours (paper) | 47.3 | 32.2 | 47.7 | 39.9 | 45.0 | 42.4 |\n\n"
    << "| Method | P car | P large | P tw | P ped | P grp | Prec. |\n"
    << "|---|---|---|---|---|---|---|\n"
    << "| Ours (paper) | 16.4 | 5.4 | 27.6 | 14.1 | 17.0 | 16.1 |\n\n"
    << "(The paper's overall Recall/Prec. equal the mean over the five classes; `all` in "
       "metrics.json is pooled over classes, so both are shown above.)\n";

  o << "\n## Input\n\n| run | scans | detections | skipped nonfinite | unknown sensor | empty scan "
       "| time backwards | decimated |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    const auto& in = r.metrics.input;
    o << "| " << runLabel(r) << " | " << in.scans << " | " << in.detections << " | "
      << in.skipped_nonfinite << " | " << in.skipped_unknown_sensor << " | "
      << in.skipped_empty_scan << " | " << in.skipped_time_backwards << " | "
      << in.skipped_decimated << " |\n";
  }

  o << "\n## Definitions\n\n"
    << "- Frame: one radar scan timestamp; the state after processing that scan is scored.\n"
    << "- Ground truth: " << ctx.gt_source << ". A ground-truth object counts in a frame when its "
    << "track has at least one labelled detection in the frame's window (the scans of the last "
    << fmt(ctx.gt_window_s, 2) << " s up to and including the frame) and its centre is inside the "
    << "grid; label_id 9, 10 (and 11, static) never count.\n"
    << "- Centre of a ground-truth object: " << ctx.centre_definition << ".\n";
  if (!ctx.grid_description.empty()) o << "- Grid: " << ctx.grid_description << ".\n";
  if (!ctx.score_definition.empty()) o << "- Prediction score: " << ctx.score_definition << ".\n";
  o << "- Table I: per frame, predictions and counted ground truth are matched one-to-one by 2-D "
       "centre distance, smallest distances first, with a 2 m gate (distance < 2 m), "
       "class-agnostic. recall = matched / counted ground truth and precision = matched / "
       "predictions, pooled over all frames; Δx = mean centre distance of matched pairs; Δv = mean "
       "‖v_pred − v_gt‖ of matched pairs (pairs whose ground truth has a velocity); N.P. = mean "
       "particle count per frame.\n"
    << "- Table II: nuScenes centre-distance AP per class, thresholds {0.5, 1, 2, 4} m (distance "
       "strictly below the threshold), predictions in score order (ties: later prediction first), "
       "each matched to the nearest untaken ground truth of its class in its frame; precision "
       "resampled at 101 recall points (numpy.interp, no envelope), points with recall ≤ 0.1 "
       "dropped, precision − 0.1 clipped at 0, normalised by 0.9; AP = mean over the thresholds, "
       "mAP = mean over the five classes. Per-class recall/precision: the same matching at 2 m "
       "with "
       "all predictions kept; pooled = Σ TP / Σ ground truth (resp. predictions).\n"
    << "- Undefined ratios (no ground truth, no predictions, no matches) are reported as 0.\n";
  for (const auto& n : ctx.notes) o << "- " << n << "\n";
  return o.str();
}

void writeReport(const std::string& path, const std::vector<ReportRun>& runs,
                 const ReportContext& context) {
  writeFileAtomically(path, renderReportMarkdown(runs, context));
}

}  // namespace rdogm::eval
