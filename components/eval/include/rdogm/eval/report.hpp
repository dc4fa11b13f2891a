// report.md: the paper's Tables I and II for one or more runs, the definitions used, and the
// paper's published numbers for reference.
#pragma once

#include <string>
#include <vector>

#include "rdogm/eval/metrics.hpp"

namespace rdogm::eval {

/// One run to show (e.g. radar_centric and hsbof_rs on the same data).
struct ReportRun {
  std::string label;  ///< row name, e.g. "radar_centric (ours)"; empty → metrics.mode
  Metrics metrics;
};

/// What the report states about how the numbers were made.
struct ReportContext {
  std::string title = "Evaluation report";
  std::string dataset;  ///< e.g. the dataset directory or scenario name
  std::string gt_source = "objects_gt.csv (exact simulated objects)";
  std::string centre_definition = "the exact simulated object centre";
  double gt_window_s = 0.5;
  std::string grid_description;    ///< e.g. "100 m × 100 m at 0.2 m, centred on the ego vehicle"
  std::string score_definition;    ///< how the prediction score (confidence) is made
  std::vector<std::string> notes;  ///< extra lines, each a bullet
  /// The runs table shows the cycle time columns (false where no cycle time was measured, e.g.
  /// the recorder's report of what came over DDS).
  bool cycle_times = true;
};

/// Markdown text. Runs are shown side by side (one row per run) in each table; the paper's rows
/// follow in their own tables. Percentages with one decimal, distances with two.
std::string renderReportMarkdown(const std::vector<ReportRun>& runs, const ReportContext& context);

/// renderReportMarkdown to `path`, atomically.
void writeReport(const std::string& path, const std::vector<ReportRun>& runs,
                 const ReportContext& context);

}  // namespace rdogm::eval
