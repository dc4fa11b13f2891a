#include "rdogm/recorder/recorder_core.hpp"

#include <cstdio>
#include <stdexcept>

#include "rdogm/eval/metrics_json.hpp"
#include "rdogm/eval/report.hpp"

namespace fs = std::filesystem;

namespace rdogm::recorder {

RecorderCore::RecorderCore(const RecorderOptions& options)
    : opt_(options),
      dataset_(radarscenes::Dataset::open(
          options.dataset_dir, options.reader_config.empty()
                                   ? radarscenes::ReaderOptions{}
                                   : radarscenes::ReaderOptions::fromYaml(options.reader_config))) {
  reader_.emplace(radarscenes::SequenceReader::open(dataset_, opt_.sequence));
  const auto& stamps = reader_->scanTimestamps();
  expected_ = stamps.size();
  final_scan_us_ = stamps.empty() ? 0 : stamps.back();
  const fs::path gt_path = fs::path(dataset_.sequenceDir(opt_.sequence)) / "objects_gt.csv";
  eval::GtWindowConfig wcfg;
  wcfg.window_s = opt_.gt_window_s;
  gt_ = std::make_unique<eval::SequenceGroundTruth>(gt_path.string(), fs::is_regular_file(gt_path),
                                                    wcfg);
  fs::create_directories(opt_.out_dir);
  if (opt_.render) fs::create_directories(fs::path(opt_.out_dir) / "frames");
  objects_file_.open(fs::path(opt_.out_dir) / "objects.csv.tmp");
  if (!objects_file_) throw std::runtime_error(opt_.out_dir + ": cannot write objects.csv");
  objects_csv_ = std::make_unique<eval::ObjectsCsvWriter>(objects_file_);
}

RecorderCore::~RecorderCore() = default;

void RecorderCore::advanceGroundTruthTo(std::int64_t timestamp_us) {
  // Feed every scan up to the frame's time into the ground-truth window (scans the DOGM skipped
  // still carry labels).
  while (!reader_done_ && last_scan_us_ < timestamp_us) {
    if (!reader_->next(rec_)) {
      reader_done_ = true;
      break;
    }
    last_scan_us_ = rec_.scan.timestamp_us;
    points_.resize(rec_.labels.size());
    for (std::size_t k = 0; k < rec_.labels.size(); ++k) {
      points_[k].track_id = rec_.labels[k].track_id;
      points_[k].label_id = rec_.labels[k].label_id;
      points_[k].x_m = rec_.labels[k].x_seq_m;
      points_[k].y_m = rec_.labels[k].y_seq_m;
    }
    gt_->addScan(last_scan_us_, points_);
  }
}

void RecorderCore::addGrid(const GridSnapshot& grid) {
  if (pending_.size() >= kMaxPendingGrids) pending_.pop_front();
  pending_.push_back(grid);
  flush(false);
}

void RecorderCore::addObjects(std::int64_t timestamp_us, const std::vector<ObjectState>& objects) {
  pending_objects_.emplace_back(timestamp_us, objects);
  flush(false);
}

void RecorderCore::flush(bool final) {
  while (!pending_objects_.empty()) {
    const std::int64_t t = pending_objects_.front().first;
    while (!pending_.empty() && pending_.front().timestamp_us < t) pending_.pop_front();
    const bool have = !pending_.empty() && pending_.front().timestamp_us == t;
    const bool never = !pending_.empty() && pending_.front().timestamp_us > t;
    if (!have && !never && !final) return;  // its grid is still on the way
    if (have) {
      std::swap(grid_, pending_.front());
      pending_.pop_front();
      have_grid_ = true;
    }
    scoreFrame(t, pending_objects_.front().second, have ? &grid_ : nullptr);
    pending_objects_.pop_front();
  }
}

void RecorderCore::scoreFrame(std::int64_t timestamp_us, const std::vector<ObjectState>& objects,
                              const GridSnapshot* grid) {
  advanceGroundTruthTo(timestamp_us);
  if (last_scan_us_ != timestamp_us) {
    ++unknown_frames_;
    return;
  }
  eval::EvalFrame frame;
  frame.sequence = opt_.sequence;
  frame.timestamp_us = timestamp_us;
  frame.predictions = objects;
  eval::GridBounds bounds;
  if (grid != nullptr) {
    frame.num_particles = grid->num_particles;
    bounds = eval::GridBounds{grid->origin_x_m, grid->origin_y_m,
                              grid->origin_x_m + grid->width * grid->resolution_m,
                              grid->origin_y_m + grid->height * grid->resolution_m};
  } else {
    ++frames_without_grid_;
    const double size_m = have_grid_ ? grid_.width * grid_.resolution_m : 100.0;
    bounds = eval::GridBounds::centredOn(rec_.scan.ego.x_m, rec_.scan.ego.y_m, size_m, size_m);
  }
  frame.gt = gt_->frame(timestamp_us, bounds);
  evaluator_.addFrame(frame);
  objects_csv_->write(opt_.sequence, timestamp_us, objects);
  if (opt_.render && grid != nullptr &&
      frames_ % static_cast<std::size_t>(opt_.render_every) == 0) {
    renderFrame(timestamp_us, objects, frame.gt);
  }
  last_objects_ = objects;
  last_gt_ = frame.gt;
  ++frames_;
}

bool RecorderCore::complete() const {
  return expected_ == 0 || (frames_ > 0 && last_scan_us_ >= final_scan_us_);
}

void RecorderCore::renderFrame(std::int64_t timestamp_us, const std::vector<ObjectState>& objects,
                               const std::vector<eval::GtObject>& gt) {
  std::vector<render::GtBox> boxes;
  boxes.reserve(gt.size());
  for (const auto& g : gt) {
    boxes.push_back(render::GtBox{g.x_m, g.y_m, g.length_m, g.width_m, g.yaw_rad, g.cls});
  }
  render::renderFrame(grid_, objects, boxes, opt_.render_options, image_);
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06zu_%lld.png", frames_,
                static_cast<long long>(timestamp_us));
  render::writePng(image_, (fs::path(opt_.out_dir) / "frames" / name).string());
  last_rendered_us_ = timestamp_us;
}

void RecorderCore::finish() {
  flush(true);
  if (opt_.render && have_grid_ && grid_.timestamp_us != last_rendered_us_ &&
      grid_.timestamp_us == last_scan_us_) {
    renderFrame(grid_.timestamp_us, last_objects_, last_gt_);
  }
  objects_file_.close();
  const fs::path out(opt_.out_dir);
  fs::rename(out / "objects.csv.tmp", out / "objects.csv");

  eval::Metrics m = evaluator_.metrics();
  m.mode = opt_.mode;
  m.sequences = {opt_.sequence};
  const radarscenes::ReadStats& st = reader_->stats();
  m.input.scans = st.scans;
  m.input.detections = st.detections;
  m.input.skipped_nonfinite = st.nonfinite;
  m.input.skipped_unknown_sensor = st.unknown_sensor;
  m.input.skipped_empty_scan = st.empty_scan;
  m.input.skipped_time_backwards = st.time_backwards;
  m.input.skipped_decimated = st.decimated;
  eval::writeMetricsJson(m, (out / "metrics.json").string());

  eval::ReportContext ctx;
  ctx.title = "Pipeline report (" + opt_.sequence + ", over Fast DDS)";
  ctx.dataset = opt_.dataset_dir;
  ctx.gt_window_s = opt_.gt_window_s;
  if (!gt_->fromFile()) {
    ctx.gt_source = "point labels (track_id groups in the frame's window)";
    ctx.centre_definition = "mean of the track's labelled points in the window";
  }
  ctx.grid_description = have_grid_
                             ? std::to_string(grid_.width) + " x " + std::to_string(grid_.height) +
                                   " cells at " + std::to_string(grid_.resolution_m) +
                                   " m, centred on the ego vehicle"
                             : "no grid received";
  ctx.score_definition = "as published by dogm_node (particle age and weight)";
  ctx.notes.push_back("Grids and objects received over DDS: " + std::to_string(frames_) + " of " +
                      std::to_string(expected_) + " scans of the sequence" +
                      (unknown_frames_ ? "; " + std::to_string(unknown_frames_) +
                                             " frames with an unknown timestamp ignored"
                                       : std::string()) +
                      (frames_without_grid_ ? "; " + std::to_string(frames_without_grid_) +
                                                  " frames scored without their grid"
                                            : std::string()) +
                      ".");
  ctx.cycle_times = false;
  ctx.notes.push_back(
      "Cycle times are not carried over DDS (metrics.json has timing_ms 0): dogm_node logs its "
      "cycle median in its status line (logs/dogm_node.log), dogm_eval measures it in-process.");
  const std::string md = eval::renderReportMarkdown({eval::ReportRun{opt_.mode, m}}, ctx);
  std::ofstream(out / "report.md.tmp") << md;
  fs::rename(out / "report.md.tmp", out / "report.md");
}

}  // namespace rdogm::recorder
