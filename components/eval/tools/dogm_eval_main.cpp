// dogm_eval: offline, in-process evaluation of the DOGM (or of any detector's objects.csv) over a
// RadarScenes-layout dataset — paper Tables I and II. No DDS. See docs/interfaces.md and
// docs/evaluation.md.
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rdogm/common/config.hpp"
#include "rdogm/dataset/nuscenes.hpp"
#include "rdogm/dogm/pipeline.hpp"
#include "rdogm/eval/evaluator.hpp"
#include "rdogm/eval/gt_window.hpp"
#include "rdogm/eval/matching.hpp"
#include "rdogm/eval/metrics_json.hpp"
#include "rdogm/eval/objects_csv.hpp"
#include "rdogm/eval/report.hpp"
#include "rdogm/eval/sequence_gt.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/format_error.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm/render/render.hpp"

namespace fs = std::filesystem;
using namespace rdogm;

namespace {

/// A refused input: one line on stderr, exit 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string dataset;
  std::vector<std::string> sequences;
  std::vector<std::string> scenes;  // nuScenes root: scene names
  std::string format;               // empty: recognised from the folder
  std::string nuscenes_config;
  bool boxes_gt = false;
  std::string split = "validation";
  std::string mode;  // empty: the config's
  std::string config;
  std::string objects_config;
  std::string reader_config;
  std::string out;
  std::string predictions;
  std::vector<std::string> compare;
  bool render = false;
  int render_every = 10;
  double render_crop_m = 0.0;
  int render_ppc = 2;
  double gt_window_s = 0.5;
  std::uint64_t seed = 1;
  int threads = 0;  // 0: the config's compute.threads
  bool quiet = false;
  bool details = false;
  std::vector<double> trace_cell;  // world x, y (m): cell_trace.csv; empty: none
};

/// One row of cell_trace.csv: the scan's measurement of the cell at world (x, y) (if it measured
/// it) and the cell's state after the update. Nothing while the cell is outside the grid.
void writeCellTrace(std::ofstream& out, const std::string& seq, const RadarScanData& scan,
                    dogm::UpdateStatus status, const dogm::DogmFilter& filter, double x_m,
                    double y_m) {
  const dogm::GridGeometry& g = filter.geometry();
  if (!filter.initialized()) return;
  const std::int32_t c = g.cellIndex(x_m, y_m);
  if (c < 0) return;
  const bool used = status == dogm::UpdateStatus::kOk || status == dogm::UpdateStatus::kEmptyScan ||
                    status == dogm::UpdateStatus::kResetTimeJump;
  const dogm::MeasurementGrid& m = filter.lastMeasurement();
  std::size_t k = m.size();
  if (used) {
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (m.cell[i] == c) {
        k = i;
        break;
      }
    }
  }
  static const char* const kClass[] = {"unknown", "free", "occupied"};
  out << seq << ',' << scan.timestamp_us << ',' << scan.sensor.id << ',' << dogm::statusName(status)
      << ',';
  if (k < m.size()) {
    const int cls = static_cast<int>(m.cls[k]);
    out << (cls >= 0 && cls <= 2 ? kClass[cls] : "unknown") << ',' << m.det[k] << ',' << m.dist_m[k]
        << ',' << m.m_u[k] << ',' << m.m_f[k] << ',' << m.m_s[k] << ',' << m.m_d[k];
  } else {
    out << "none,-1,,,,,";
  }
  const dogm::CellGrid& cells = filter.cells();
  out << ',' << cells.p_unknown[c] << ',' << cells.p_free[c] << ',' << cells.p_static[c] << ','
      << cells.p_dynamic[c] << ',' << filter.particles().cellCount(c) << '\n';
}

/// Unmatched predictions split by cause (Table I matching), and the class confusion of matches.
struct Diagnostics {
  std::size_t unmatched = 0;
  std::size_t fragments = 0;  ///< within frag_radius of a gt already matched to another object
  std::size_t near_unmatched_gt = 0;  ///< within frag_radius of a gt that is not matched
  std::size_t false_dynamic = 0;      ///< no gt near: static structure / clutter made dynamic
  std::size_t frames_with_gt = 0;
  std::size_t frames_multi_pred_per_gt = 0;
  std::size_t matched = 0;
  std::size_t matched_class_correct = 0;
  long long confusion[kNumObjectClasses][kNumObjectClasses] = {};  ///< [gt][pred]
  double sum_clusters = 0.0, sum_clustered_particles = 0.0, sum_dynamic_cells = 0.0;
  std::size_t extraction_frames = 0;
  std::vector<double> extract_ms;
};

constexpr double kFragmentRadiusM = 6.0;  ///< "near a gt" radius for the cause split (report)

void diagnose(const eval::EvalFrame& f, double gate_m, Diagnostics& d) {
  const auto matches = eval::greedyCentreMatching(f.gt, f.predictions, gate_m);
  std::vector<char> pred_matched(f.predictions.size(), 0), gt_matched(f.gt.size(), 0);
  for (const auto& m : matches) {
    pred_matched[m.pred] = 1;
    gt_matched[m.gt] = 1;
    const int g = static_cast<int>(f.gt[m.gt].cls), p = static_cast<int>(f.predictions[m.pred].cls);
    ++d.confusion[g][p];
    ++d.matched;
    if (g == p) ++d.matched_class_correct;
  }
  if (!f.gt.empty()) ++d.frames_with_gt;
  bool multi = false;
  for (std::size_t k = 0; k < f.predictions.size(); ++k) {
    if (pred_matched[k]) continue;
    ++d.unmatched;
    const ObjectState& o = f.predictions[k];
    double best = 1e300;
    std::size_t bi = 0;
    for (std::size_t g = 0; g < f.gt.size(); ++g) {
      const double dd = std::hypot(o.x_m - f.gt[g].x_m, o.y_m - f.gt[g].y_m);
      if (dd < best) {
        best = dd;
        bi = g;
      }
    }
    if (best < kFragmentRadiusM) {
      if (gt_matched[bi]) {
        ++d.fragments;
        multi = true;
      } else {
        ++d.near_unmatched_gt;
      }
    } else {
      ++d.false_dynamic;
    }
  }
  if (multi) ++d.frames_multi_pred_per_gt;
}

std::string fmt(double v, int prec = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(prec);
  s << v;
  return s.str();
}

nlohmann::ordered_json diagnosticsJson(const Diagnostics& d) {
  nlohmann::ordered_json j;
  j["unmatched_predictions"] = d.unmatched;
  j["fragments"] = d.fragments;
  j["near_unmatched_gt"] = d.near_unmatched_gt;
  j["false_dynamic"] = d.false_dynamic;
  j["matched"] = d.matched;
  j["matched_class_correct"] = d.matched_class_correct;
  nlohmann::ordered_json conf = nlohmann::ordered_json::object();
  for (int g = 0; g < kNumObjectClasses; ++g) {
    nlohmann::ordered_json row = nlohmann::ordered_json::object();
    for (int p = 0; p < kNumObjectClasses; ++p) {
      row[objectClassName(static_cast<ObjectClass>(p))] = d.confusion[g][p];
    }
    conf[objectClassName(static_cast<ObjectClass>(g))] = row;
  }
  j["confusion_gt_by_pred"] = conf;
  const double nf = d.extraction_frames ? static_cast<double>(d.extraction_frames) : 1.0;
  j["mean_clusters"] = d.sum_clusters / nf;
  j["mean_clustered_particles"] = d.sum_clustered_particles / nf;
  j["mean_dynamic_cells"] = d.sum_dynamic_cells / nf;
  j["extract_median_ms"] = eval::percentileLinear(d.extract_ms, 50.0);
  return j;
}

std::vector<std::string> diagnosticsNotes(const Diagnostics& d, bool predictions_mode) {
  std::vector<std::string> n;
  const double u = d.unmatched ? static_cast<double>(d.unmatched) : 1.0;
  n.push_back(
      "Unmatched predictions (Table I): " + std::to_string(d.unmatched) + "; fragments (within " +
      fmt(kFragmentRadiusM, 0) +
      " m of a ground-truth object already matched to another prediction): " +
      std::to_string(d.fragments) + " (" + fmt(100.0 * d.fragments / u, 1) +
      " %); near an unmatched ground truth (centre error ≥ 2 m): " +
      std::to_string(d.near_unmatched_gt) + " (" + fmt(100.0 * d.near_unmatched_gt / u, 1) +
      " %); no ground truth within " + fmt(kFragmentRadiusM, 0) +
      " m (false dynamic cells: static structure or clutter): " + std::to_string(d.false_dynamic) +
      " (" + fmt(100.0 * d.false_dynamic / u, 1) + " %).");
  if (d.matched) {
    n.push_back("Class of Table I matches correct: " + std::to_string(d.matched_class_correct) +
                " / " + std::to_string(d.matched) + " (" +
                fmt(100.0 * d.matched_class_correct / d.matched, 1) +
                " %); a wrong class is a false positive in Table II.");
  }
  std::string conf =
      "Class confusion of Table I matches (rows ground truth, columns predicted; car, "
      "large_vehicle, two_wheeler, pedestrian, pedestrian_group): ";
  for (int g = 0; g < kNumObjectClasses; ++g) {
    conf += std::string(g ? "; " : "") + objectClassName(static_cast<ObjectClass>(g)) + " [";
    for (int p = 0; p < kNumObjectClasses; ++p) {
      conf += (p ? " " : "") + std::to_string(d.confusion[g][p]);
    }
    conf += "]";
  }
  n.push_back(conf + ".");
  if (!predictions_mode && d.extraction_frames) {
    const double nf = static_cast<double>(d.extraction_frames);
    n.push_back("Per frame on average: " + fmt(d.sum_dynamic_cells / nf, 1) +
                " dynamic cells with particles, " + fmt(d.sum_clustered_particles / nf, 0) +
                " particles clustered, " + fmt(d.sum_clusters / nf, 2) +
                " HDBSCAN* clusters; extraction median " +
                fmt(eval::percentileLinear(d.extract_ms, 50.0), 2) + " ms.");
  }
  return n;
}

/// A temporary folder removed on destruction (the RadarScenes-layout copy of a nuScenes scene).
class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "dogm_eval_nuscenes_XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("cannot create a temporary folder in " +
                               fs::temp_directory_path().string());
    }
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// One sequence to evaluate and the dataset it is in; a nuScenes scene is converted to the
/// RadarScenes layout (a temporary folder) only when its turn comes.
struct EvalSource {
  std::optional<radarscenes::Dataset> dataset;  ///< empty: the nuScenes scene `sequence`
  std::string sequence;
};

/// The output directory's staging area: everything is written here and moved into place at the
/// end; on failure it is removed, so no partial output (and no metrics.json) is left.
class Staging {
 public:
  explicit Staging(const fs::path& out) : out_(out) {
    fs::create_directories(out_);
    dir_ = out_ / (".dogm_eval.tmp." + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Staging() {
    std::error_code ec;
    if (!committed_) fs::remove_all(dir_, ec);
  }
  fs::path path(const std::string& name) const { return dir_ / name; }
  /// Moves the staged files into OUT_DIR, metrics.json last.
  void commit() {
    std::vector<fs::path> items;
    for (const auto& e : fs::directory_iterator(dir_)) items.push_back(e.path());
    std::sort(items.begin(), items.end(), [](const fs::path& a, const fs::path& b) {
      const bool am = a.filename() == "metrics.json", bm = b.filename() == "metrics.json";
      return am != bm ? bm : a < b;
    });
    for (const fs::path& p : items) {
      const fs::path dst = out_ / p.filename();
      if (fs::is_directory(p)) fs::remove_all(dst);
      fs::rename(p, dst);
    }
    fs::remove_all(dir_);
    committed_ = true;
  }

 private:
  fs::path out_, dir_;
  bool committed_ = false;
};

int run(const Options& opt) {
  if (opt.render_every < 1) throw InputError("--render-every must be >= 1");
  if (!(opt.gt_window_s > 0.0) || !std::isfinite(opt.gt_window_s)) {
    throw InputError("--gt-window must be a number > 0");
  }
  if (opt.render_ppc < 1) throw InputError("--render-scale must be >= 1");
  const std::string cfg_dir = config::shippedConfigDir(RDOGM_CONFIG_DIR);
  const bool predictions_mode = !opt.predictions.empty();
  const bool trace = !opt.trace_cell.empty();
  if (trace) {
    if (opt.trace_cell.size() != 2 || !std::isfinite(opt.trace_cell[0]) ||
        !std::isfinite(opt.trace_cell[1])) {
      throw InputError("--trace-cell takes two finite numbers: X Y (m, sequence frame)");
    }
    if (predictions_mode) throw InputError("--trace-cell runs the filter: not with --predictions");
  }

  dogm::DogmParams params =
      dogm::DogmParams::fromYamlFile(opt.config.empty() ? cfg_dir + "/dogm.yaml" : opt.config);
  if (!opt.mode.empty()) {
    // --mode sets every switch to its preset: an ablation written in the config would be lost.
    const std::string w = params.modeResetWarning("dogm_eval", opt.mode);
    if (!w.empty()) std::cerr << w << '\n';
  }
  if (opt.mode == "radar_centric") {
    params.applyMode(dogm::Mode::kRadarCentric);
  } else if (opt.mode == "hsbof_rs") {
    params.applyMode(dogm::Mode::kHsbofRs);
  } else if (!opt.mode.empty()) {
    throw InputError("--mode must be radar_centric or hsbof_rs (got '" + opt.mode + "')");
  }
  if (opt.threads != 0) {
    if (opt.threads < 1 || opt.threads > 2) throw InputError("--threads must be 1 or 2");
    params.compute.threads = opt.threads;
  }
  params.validate();
  const dogm::ObjectParams oparams = dogm::ObjectParams::fromYamlFile(
      opt.objects_config.empty() ? cfg_dir + "/objects.yaml" : opt.objects_config);
  const radarscenes::ReaderOptions ropts = radarscenes::ReaderOptions::fromYaml(
      opt.reader_config.empty() ? cfg_dir + "/sim/radarscenes_reader.yaml" : opt.reader_config);

  if (!fs::is_directory(opt.dataset))
    throw InputError("--dataset: not a directory: " + opt.dataset);
  if (!opt.format.empty() && opt.format != "radarscenes" && opt.format != "nuscenes") {
    throw InputError("--format must be radarscenes or nuscenes (got '" + opt.format + "')");
  }
  const bool nuscenes = opt.format == "nuscenes" ||
                        (opt.format.empty() && !dataset::nuScenesVersionDir(opt.dataset).empty());
  std::vector<EvalSource> sources;
  std::unique_ptr<TempFolder> converted;  // a nuScenes scene in the RadarScenes layout
  dataset::NuScenesOptions nuscenes_options;
  std::vector<std::string> input_notes;
  if (nuscenes) {
    if (!opt.sequences.empty()) {
      throw InputError(
          "--sequence names a RadarScenes-layout sequence; a nuScenes root takes "
          "--scene NAME");
    }
    const dataset::NuScenesOptions nopts = dataset::NuScenesOptions::fromYaml(
        opt.nuscenes_config.empty() ? cfg_dir + "/nuscenes_reader.yaml" : opt.nuscenes_config);
    const std::vector<std::string> all = dataset::nuScenesSceneNames(opt.dataset);
    for (const std::string& s : opt.scenes) {
      if (std::find(all.begin(), all.end(), s) == all.end()) {
        throw InputError("--scene: no scene named '" + s + "' in " + opt.dataset);
      }
    }
    nuscenes_options = nopts;
    converted = std::make_unique<TempFolder>();
    for (const std::string& scene_name : opt.scenes.empty() ? all : opt.scenes) {
      sources.push_back(EvalSource{std::nullopt, scene_name});
    }
  } else {
    if (!opt.scenes.empty()) {
      throw InputError("--scene needs a nuScenes root (a folder with v1.0-*/scene.json); " +
                       opt.dataset + " is read as a RadarScenes-layout dataset");
    }
    const radarscenes::Dataset ds = radarscenes::Dataset::open(opt.dataset, ropts);
    std::vector<std::string> seqs;
    if (opt.sequences.empty()) {
      if (opt.split != "validation" && opt.split != "train" && opt.split != "all") {
        throw InputError("--split must be validation, train or all (got '" + opt.split + "')");
      }
      seqs = ds.sequenceNames(opt.split);
      if (seqs.empty()) throw InputError("--split " + opt.split + ": no sequences in the dataset");
    } else {
      for (const std::string& s : opt.sequences) {
        if (!fs::is_directory(ds.sequenceDir(s)))
          throw InputError("--sequence: no such sequence: " + s);
      }
      seqs = opt.sequences;
    }
    for (const std::string& s : seqs) sources.push_back(EvalSource{ds, s});
  }

  // Predictions to score (--predictions), grouped by (sequence, timestamp).
  std::map<std::pair<std::string, std::int64_t>, std::vector<ObjectState>> given;
  if (predictions_mode) given = eval::groupObjectsByFrame(eval::readObjectsCsv(opt.predictions));

  std::vector<eval::ReportRun> compare_runs;
  for (const std::string& c : opt.compare) {
    try {
      compare_runs.push_back(eval::ReportRun{"", eval::readMetricsJson(c)});
    } catch (const std::exception& e) {
      throw InputError(std::string("--compare: ") + e.what());
    }
  }

  Staging stage(opt.out);
  std::ofstream objects_out(stage.path("objects.csv"));
  if (!objects_out) throw std::runtime_error(opt.out + ": cannot write objects.csv");
  eval::ObjectsCsvWriter objects_csv(objects_out);
  if (opt.render) fs::create_directories(stage.path("frames"));
  std::ofstream details_out, gt_details_out, frame_details_out;
  if (opt.details) {
    frame_details_out.open(stage.path("frame_details.csv"));
    frame_details_out
        << "sequence,timestamp_us,particles,dynamic_cells,clustered_particles,clusters,"
           "dropped_small,dropped_slow,dropped_long,dropped_incoherent,unproven,not_moving,"
           "not_vacated,objects,gt\n";
    gt_details_out.open(stage.path("gt_details.csv"));
    gt_details_out
        << "sequence,timestamp_us,track_id,class,x,y,vx,vy,nearest_pred_m,pred_vx,pred_vy,"
           "cells_1m,dynamic_cells_1m,static_cells_1m,free_cells_1m,unknown_cells_1m,"
           "particles_1m\n";
  }
  std::ofstream trace_out;
  if (trace) {
    trace_out.open(stage.path("cell_trace.csv"));
    trace_out << "sequence,timestamp_us,sensor_id,status,measured,detection,distance_m,m_unknown,"
                 "m_free,m_static,m_dynamic,p_unknown,p_free,p_static,p_dynamic,particles\n";
  }
  if (opt.details && !predictions_mode) {
    details_out.open(stage.path("objects_details.csv"));
    details_out << "sequence,timestamp_us,object_id,class,score,speed_mps,length,width,"
                   "num_particles,cells,mass,mean_age_s,velocity_std_mps,mean_p_dynamic,"
                   "nearest_gt_m,nearest_gt_class\n";
  }

  eval::Evaluator evaluator;
  eval::Metrics metrics;
  Diagnostics diag;
  bool any_points_gt = false, any_file_gt = false;
  const double grid_size_m = params.grid.size_m;
  render::RenderOptions ropt;
  ropt.crop_half_size_m = opt.render_crop_m;
  ropt.pixels_per_cell = opt.render_ppc;
  render::Image image;
  GridSnapshot snap;
  std::vector<render::GtBox> gt_boxes;
  const auto wall0 = std::chrono::steady_clock::now();

  for (const EvalSource& source : sources) {
    const std::string& seq = source.sequence;
    std::optional<radarscenes::Dataset> scene_dataset;
    if (!source.dataset) {  // a nuScenes scene: written in the RadarScenes layout, read from there
      dataset::NuScenesScene scene =
          dataset::NuScenesScene::open(opt.dataset, seq, nuscenes_options);
      const fs::path dir = converted->path() / seq;
      dataset::convertNuScenesScene(scene, dir.string(), opt.boxes_gt);
      const std::string line = "nuScenes " + seq + " (" +
                               (scene.sweeps() ? "sweeps, each radar at its native rate"
                                               : "key frames only, each radar at about 2 Hz") +
                               "): " + scene.stats().summary();
      if (!opt.quiet) std::fprintf(stderr, "dogm_eval: %s\n", line.c_str());
      input_notes.push_back(line + ".");
      scene_dataset.emplace(radarscenes::Dataset::open(dir.string(), ropts));
    }
    const radarscenes::Dataset& ds = source.dataset ? *source.dataset : *scene_dataset;
    radarscenes::SequenceReader reader = radarscenes::SequenceReader::open(ds, seq);
    const std::size_t total = reader.scanTimestamps().size();
    // Ground truth: objects_gt.csv where present.
    const fs::path gt_path = fs::path(ds.sequenceDir(seq)) / "objects_gt.csv";
    const bool have_gt_file = fs::is_regular_file(gt_path);
    if (have_gt_file) {
      any_file_gt = true;
    } else {
      any_points_gt = true;
    }
    // The same ground truth as the recorder's (over DDS): rdogm/eval/sequence_gt.hpp.
    eval::GtWindowConfig wcfg;
    wcfg.window_s = opt.gt_window_s;
    eval::SequenceGroundTruth ground_truth(gt_path.string(), have_gt_file, wcfg);
    // The same road as dogm_node's: filter, object extraction, tracks reset with the filter.
    dogm::Pipeline pipeline(params, oparams, opt.seed);
    const dogm::DogmFilter& filter = pipeline.filter();
    const dogm::ObjectExtractor& extractor = pipeline.extractor();
    radarscenes::ScanRecord rec;
    std::vector<eval::LabelledPoint> pts;
    eval::EvalFrame frame;
    std::size_t frames = 0;
    auto last_progress = std::chrono::steady_clock::now();
    const auto seq_start = last_progress;
    const std::vector<ObjectState> no_objects;

    while (reader.next(rec)) {
      const std::int64_t t = rec.scan.timestamp_us;
      pts.resize(rec.labels.size());
      for (std::size_t k = 0; k < rec.labels.size(); ++k) {
        pts[k].track_id = rec.labels[k].track_id;
        pts[k].label_id = rec.labels[k].label_id;
        pts[k].x_m = rec.labels[k].x_seq_m;
        pts[k].y_m = rec.labels[k].y_seq_m;
      }
      ground_truth.addScan(t, pts);
      frame.sequence = seq;
      frame.timestamp_us = t;
      eval::GridBounds bounds;
      dogm::UpdateStatus scan_status = dogm::UpdateStatus::kOk;
      if (!predictions_mode) {
        // A skipped scan (time backwards, unusable pose) changes nothing: the frame scores the
        // objects of the unchanged state.
        const dogm::ScanOutcome& outcome = pipeline.process(rec.scan);
        scan_status = outcome.update.status;
        frame.predictions = pipeline.objects();
        const double extract_ms = outcome.extract ? pipeline.lastExtractMs() : 0.0;
        evaluator.addCycleTimeMs(outcome.update_ms + extract_ms);
        if (outcome.extract) diag.extract_ms.push_back(extract_ms);
        const auto& st = extractor.lastStats();
        diag.sum_clusters += static_cast<double>(st.clusters);
        diag.sum_clustered_particles += static_cast<double>(st.clustered_particles);
        diag.sum_dynamic_cells += static_cast<double>(st.dynamic_cells);
        ++diag.extraction_frames;
        frame.num_particles = static_cast<double>(filter.numParticles());
        const dogm::GridGeometry& g = filter.geometry();
        bounds =
            eval::GridBounds{g.origin_x_m, g.origin_y_m, g.origin_x_m + g.width * g.resolution_m,
                             g.origin_y_m + g.height * g.resolution_m};
      } else {
        const auto it = given.find({seq, t});
        frame.predictions = it == given.end() ? no_objects : it->second;
        frame.num_particles = 0.0;
        bounds = eval::GridBounds::centredOn(rec.scan.ego.x_m, rec.scan.ego.y_m, grid_size_m,
                                             grid_size_m);
      }
      frame.gt = ground_truth.frame(t, bounds);
      evaluator.addFrame(frame);
      diagnose(frame, 2.0, diag);
      objects_csv.write(seq, t, frame.predictions);
      if (trace_out.is_open()) {
        writeCellTrace(trace_out, seq, rec.scan, scan_status, filter, opt.trace_cell[0],
                       opt.trace_cell[1]);
      }
      if (frame_details_out.is_open() && !predictions_mode) {
        const auto& st = extractor.lastStats();
        frame_details_out << seq << ',' << t << ',' << filter.numParticles() << ','
                          << st.dynamic_cells << ',' << st.clustered_particles << ',' << st.clusters
                          << ',' << st.dropped_small << ',' << st.dropped_slow << ','
                          << st.dropped_long << ',' << st.dropped_incoherent << ',' << st.unproven
                          << ',' << st.not_moving << ',' << st.not_vacated << ','
                          << frame.predictions.size() << ',' << frame.gt.size() << '\n';
      }
      if (gt_details_out.is_open()) {
        for (const auto& g : frame.gt) {
          double best = 1e9, pvx = 0.0, pvy = 0.0;
          for (const auto& o : frame.predictions) {
            const double d = std::hypot(o.x_m - g.x_m, o.y_m - g.y_m);
            if (d < best) {
              best = d;
              pvx = o.vx_mps;
              pvy = o.vy_mps;
            }
          }
          gt_details_out << seq << ',' << t << ',' << g.track_id << ',' << objectClassName(g.cls)
                         << ',' << g.x_m << ',' << g.y_m << ',' << g.vx_mps << ',' << g.vy_mps
                         << ',' << best << ',' << pvx << ',' << pvy;
          // Grid state around the object's centre (1 m radius): which state dominates there.
          int counts[4] = {0, 0, 0, 0}, ncell = 0;
          std::size_t npart = 0;
          if (!predictions_mode) {
            const dogm::GridGeometry& geo = filter.geometry();
            constexpr double kR = 1.0;
            const int rc = static_cast<int>(std::ceil(kR / geo.resolution_m));
            const int c0 = geo.colOf(g.x_m), r0 = geo.rowOf(g.y_m);
            for (int dr = -rc; dr <= rc; ++dr) {
              for (int dc = -rc; dc <= rc; ++dc) {
                if (!geo.inside(c0 + dc, r0 + dr)) continue;
                if (std::hypot(dc, dr) * geo.resolution_m > kR) continue;
                const int ci = (r0 + dr) * geo.width + (c0 + dc);
                ++ncell;
                ++counts[filter.cells().argmax(ci)];
                npart += filter.particles().cellCount(ci);
              }
            }
          }
          gt_details_out << ',' << ncell << ',' << counts[dogm::kD] << ',' << counts[dogm::kS]
                         << ',' << counts[dogm::kF] << ',' << counts[dogm::kU] << ',' << npart
                         << '\n';
        }
      }
      if (details_out.is_open()) {
        const auto& det = extractor.details();
        for (std::size_t k = 0; k < frame.predictions.size() && k < det.size(); ++k) {
          const ObjectState& o = frame.predictions[k];
          double best = 1e9;
          const char* best_cls = "";
          for (const auto& g : frame.gt) {
            const double d = std::hypot(o.x_m - g.x_m, o.y_m - g.y_m);
            if (d < best) {
              best = d;
              best_cls = objectClassName(g.cls);
            }
          }
          details_out << seq << ',' << t << ',' << o.id << ',' << objectClassName(o.cls) << ','
                      << o.score << ',' << std::hypot(o.vx_mps, o.vy_mps) << ',' << o.length_m
                      << ',' << o.width_m << ',' << o.num_particles << ',' << det[k].cells << ','
                      << det[k].mass << ',' << det[k].mean_age_s << ',' << det[k].velocity_std_mps
                      << ',' << det[k].mean_p_dynamic << ',' << best << ',' << best_cls << '\n';
        }
      }

      if (opt.render && !predictions_mode &&
          frames % static_cast<std::size_t>(opt.render_every) == 0) {
        filter.snapshot(snap);
        gt_boxes.clear();
        for (const eval::GtObject& g : frame.gt) {
          gt_boxes.push_back(render::GtBox{g.x_m, g.y_m, g.length_m, g.width_m, g.yaw_rad, g.cls});
        }
        render::renderFrame(snap, frame.predictions, gt_boxes, ropt, image);
        char name[96];
        std::snprintf(name, sizeof name, "%s_%06zu.png", seq.c_str(), frames);
        render::writePng(image, stage.path("frames/" + std::string(name)).string());
      }
      ++frames;
      const auto now = std::chrono::steady_clock::now();
      if (!opt.quiet && std::chrono::duration<double>(now - last_progress).count() >= 2.0) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - seq_start).count();
        std::fprintf(stderr, "dogm_eval: %s frame %zu/%zu (%.0f frames/s)\n", seq.c_str(), frames,
                     total, el > 0 ? frames / el : 0.0);
      }
    }
    const radarscenes::ReadStats& rs = reader.stats();
    metrics.input.scans += rs.scans;
    metrics.input.detections += rs.detections;
    metrics.input.skipped_nonfinite += rs.nonfinite;
    metrics.input.skipped_unknown_sensor += rs.unknown_sensor;
    metrics.input.skipped_empty_scan += rs.empty_scan;
    metrics.input.skipped_time_backwards += rs.time_backwards;
    metrics.input.skipped_decimated += rs.decimated;
    if (!opt.quiet) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - seq_start).count();
      std::fprintf(stderr, "dogm_eval: %s done, %zu frames (%.0f frames/s); %s\n", seq.c_str(),
                   frames, el > 0 ? frames / el : 0.0, rs.summary().c_str());
    }
    if (scene_dataset) {  // the converted copy is not needed any more
      std::error_code ec;
      fs::remove_all(converted->path() / seq, ec);
    }
  }
  objects_out.flush();
  if (!objects_out) throw std::runtime_error(opt.out + ": write error on objects.csv");
  objects_out.close();
  if (details_out.is_open()) details_out.close();
  if (gt_details_out.is_open()) gt_details_out.close();
  if (frame_details_out.is_open()) frame_details_out.close();

  const eval::Metrics m = [&] {
    eval::Metrics r = evaluator.metrics();
    r.mode = predictions_mode ? "predictions" : dogm::modeName(params.mode);
    r.input = metrics.input;
    return r;
  }();
  eval::ReportContext ctx;
  ctx.title = "dogm_eval report";
  ctx.dataset = opt.dataset;
  if (any_file_gt && !any_points_gt) {
    ctx.gt_source = "objects_gt.csv (exact simulated objects)";
    ctx.centre_definition = "the exact simulated object centre (box centre), simulated velocity";
  } else {
    ctx.gt_source = any_file_gt ? "objects_gt.csv where present, else point labels"
                                : "point labels (track_id groups in the frame's window)";
    ctx.centre_definition =
        "mean of the track's labelled points in the window; velocity = least-squares slope of "
        "their positions over time (unknown below 0.1 s span); box by the RadarGNN rule";
  }
  if (nuscenes) {
    ctx.gt_source =
        opt.boxes_gt ? "nuScenes moving boxes (vehicle.moving, pedestrian.moving, a moving "
                       "cycle.with_rider) interpolated to each scan, objects_gt.csv"
                     : "nuScenes moving boxes through their radar points: a point inside a moving "
                       "box (margin in config/nuscenes_reader.yaml) carries its instance";
    if (opt.boxes_gt) {
      ctx.centre_definition =
          "the annotated box centre interpolated to the scan time, velocity "
          "from the bracketing annotations";
    }
  }
  ctx.gt_window_s = opt.gt_window_s;
  {
    std::ostringstream g;
    g << params.grid.size_m << " m × " << params.grid.size_m << " m at " << params.grid.resolution_m
      << " m, centred on the ego vehicle (world-axis aligned)";
    ctx.grid_description = g.str();
  }
  ctx.score_definition =
      predictions_mode
          ? "the score column of the predictions file"
          : "s·(1 − exp(−age/τ_age)) + (1 − s)·(1 − exp(−mass/τ_mass)), age = weight-averaged "
            "particle age, mass = summed particle weight of the cluster (s = " +
                fmt(oparams.score.age_share, 2) + ", τ_age = " + fmt(oparams.score.age_tau_s, 2) +
                " s, τ_mass = " + fmt(oparams.score.mass_tau, 2) + ")";
  if (!predictions_mode) {
    ctx.notes.push_back(std::string("Mode ") + dogm::modeName(params.mode) + ", seed " +
                        std::to_string(opt.seed) + "; a frame is one radar scan; objects are " +
                        "extracted after every scan (HDBSCAN* over the particles of cells whose "
                        "most probable state is dynamic).");
  }
  for (const std::string& s : input_notes) ctx.notes.push_back(s);
  for (const std::string& s : diagnosticsNotes(diag, predictions_mode)) ctx.notes.push_back(s);
  std::vector<eval::ReportRun> runs{eval::ReportRun{"", m}};
  for (auto& r : compare_runs) runs.push_back(r);
  eval::writeReport(stage.path("report.md").string(), runs, ctx);
  {
    nlohmann::ordered_json dj = diagnosticsJson(diag);
    eval::writeFileAtomically(stage.path("diagnostics.json").string(), dj.dump(2) + "\n");
  }
  eval::writeMetricsJson(m, stage.path("metrics.json").string());
  stage.commit();
  if (!opt.quiet) {
    const double el =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    std::fprintf(stderr,
                 "dogm_eval: %s: %lld frames in %.1f s; recall %.3f precision %.3f dx %.2f m "
                 "dv %.2f m/s particles %.0f mAP %.3f -> %s\n",
                 m.mode.c_str(), static_cast<long long>(m.frames), el, m.table1.recall,
                 m.table1.precision, m.table1.dx_m, m.table1.dv_mps, m.table1.mean_particles,
                 m.table2.map, opt.out.c_str());
  }
  return 0;
}

std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"dogm_eval: offline evaluation of the radar-centric DOGM (paper Tables I and II)"};
  app.add_option("--dataset", opt.dataset,
                 "RadarScenes-layout dataset directory, or a nuScenes root (v1.0-*/ tables)")
      ->required();
  app.add_option("--scene", opt.scenes,
                 "nuScenes scene to evaluate (repeatable; default: every scene of the root)");
  app.add_option("--format", opt.format,
                 "radarscenes | nuscenes (default: recognised from the --dataset folder)");
  app.add_option("--nuscenes-config", opt.nuscenes_config,
                 "nuScenes reader options (default config/nuscenes_reader.yaml)");
  app.add_flag("--boxes-gt", opt.boxes_gt,
               "nuScenes: score against every moving box (objects_gt.csv) instead of the boxes "
               "with radar points (point labels)");
  app.add_option("--sequence", opt.sequences,
                 "sequence to evaluate (repeatable); default: --split");
  app.add_option("--split", opt.split, "validation | train | all (when no --sequence)");
  app.add_option("--mode", opt.mode, "radar_centric | hsbof_rs (default: the config's mode)");
  app.add_option("--config", opt.config, "DOGM config (default config/dogm.yaml)");
  app.add_option("--objects-config", opt.objects_config,
                 "object extraction config (default config/objects.yaml)");
  app.add_option("--reader-config", opt.reader_config,
                 "reader options (default config/sim/radarscenes_reader.yaml)");
  app.add_option("--out", opt.out, "output directory")->required();
  app.add_option("--predictions", opt.predictions,
                 "score this objects.csv instead of running the DOGM");
  app.add_option("--gt-window", opt.gt_window_s, "ground-truth window in seconds (default 0.5)");
  app.add_option("--seed", opt.seed, "DOGM random seed (default 1)");
  app.add_option("--threads", opt.threads,
                 "compute.threads override: 2 runs the prediction beside the ISM (same results)");
  app.add_flag("--render", opt.render, "write frames/*.png");
  app.add_option("--render-every", opt.render_every, "render every k-th frame (default 10)");
  app.add_option("--render-crop", opt.render_crop_m,
                 "render only this half size (m) around the ego (default 0: whole grid)");
  app.add_option("--render-scale", opt.render_ppc, "pixels per cell (default 2)");
  app.add_option("--compare", opt.compare,
                 "metrics.json of another run to show beside this one in report.md (repeatable)");
  app.add_flag("--quiet", opt.quiet, "no progress lines");
  app.add_flag("--details", opt.details,
               "also write objects_details.csv (per-object cluster features, nearest gt)");
  app.add_option("--trace-cell", opt.trace_cell,
                 "X Y (m, sequence frame): also write cell_trace.csv, per scan the measurement "
                 "and state of that grid cell")
      ->expected(2);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "dogm_eval: %s\n", oneLine(e.what()).c_str());
    return 2;
  }
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dogm_eval: %s\n", oneLine(e.what()).c_str());
    return 2;
  }
}
