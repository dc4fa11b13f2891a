// The recorder's core (no DDS): takes the grids and objects that came over DDS, pairs them with
// the sequence's ground truth (the same code as dogm_eval), and writes objects.csv, metrics.json,
// report.md and PNG frames.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rdogm/common/types.hpp"
#include "rdogm/eval/evaluator.hpp"
#include "rdogm/eval/objects_csv.hpp"
#include "rdogm/eval/sequence_gt.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm/render/render.hpp"

namespace rdogm::recorder {

struct RecorderOptions {
  std::string dataset_dir;
  std::string sequence;
  std::string out_dir;
  std::string mode = "radar_centric";
  std::string reader_config;  ///< ReaderOptions YAML (coverage defaults, decimation)
  double gt_window_s = 0.5;
  bool render = false;
  int render_every = 10;        ///< one PNG every this many frames (and the last one)
  render::RenderOptions render_options;
};

class RecorderCore {
 public:
  /// Opens the dataset and sequence (throws radarscenes::FormatError, std::runtime_error).
  explicit RecorderCore(const RecorderOptions& options);
  ~RecorderCore();

  /// A grid that came over DDS (kept, until its objects arrive, for its particle count, its bounds
  /// and rendering; at most kMaxPendingGrids).
  void addGrid(const GridSnapshot& grid);
  /// The objects of one frame, in time order. Grids and objects travel on different topics and
  /// may arrive in either order: a frame is scored once its grid is there too (or a later grid
  /// shows that it will not come, or at finish()).
  void addObjects(std::int64_t timestamp_us, const std::vector<ObjectState>& objects);
  /// True once the objects of the sequence's last scan arrived.
  bool complete() const;
  std::size_t framesSeen() const { return frames_; }
  std::size_t framesExpected() const { return expected_; }

  /// Writes metrics.json, report.md, objects.csv (and the last frame PNG) into out_dir.
  void finish();

 private:
  void advanceGroundTruthTo(std::int64_t timestamp_us);
  void flush(bool final);
  void scoreFrame(std::int64_t timestamp_us, const std::vector<ObjectState>& objects,
                  const GridSnapshot* grid);
  void renderFrame(std::int64_t timestamp_us, const std::vector<ObjectState>& objects,
                   const std::vector<eval::GtObject>& gt);

  RecorderOptions opt_;
  radarscenes::Dataset dataset_;
  std::optional<radarscenes::SequenceReader> reader_;
  std::unique_ptr<eval::SequenceGroundTruth> gt_;
  radarscenes::ScanRecord rec_;
  bool reader_done_ = false;
  std::int64_t last_scan_us_ = 0;
  std::int64_t final_scan_us_ = 0;
  std::size_t expected_ = 0;
  std::size_t frames_ = 0;
  std::size_t unknown_frames_ = 0;
  std::size_t frames_without_grid_ = 0;
  std::vector<eval::LabelledPoint> points_;
  eval::Evaluator evaluator_;
  std::ofstream objects_file_;
  std::unique_ptr<eval::ObjectsCsvWriter> objects_csv_;
  static constexpr std::size_t kMaxPendingGrids = 32;
  std::deque<GridSnapshot> pending_;  ///< grids whose objects have not arrived yet
  std::deque<std::pair<std::int64_t, std::vector<ObjectState>>> pending_objects_;
  GridSnapshot grid_;                 ///< the grid of the last frame
  bool have_grid_ = false;
  render::Image image_;
  std::int64_t last_rendered_us_ = -1;
  std::vector<ObjectState> last_objects_;
  std::vector<eval::GtObject> last_gt_;
};

}  // namespace rdogm::recorder
