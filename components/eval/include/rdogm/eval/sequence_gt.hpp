// Ground truth of the frames of one sequence, the same for dogm_eval (in-process) and the recorder
// (over DDS): objects_gt.csv where present, else built from point labels; in both cases only
// objects that count in the frame (a labelled detection in the window, centre inside the grid).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "rdogm/eval/gt_window.hpp"
#include "rdogm/eval/objects_csv.hpp"

namespace rdogm::eval {

class SequenceGroundTruth {
 public:
  /// `objects_gt_path` empty or a missing file: ground truth from point labels.
  SequenceGroundTruth(const std::string& objects_gt_path, bool file_present,
                      GtWindowConfig window_config = {})
      : window_(window_config), from_file_(file_present) {
    if (from_file_) {
      for (const GtRow& r : readObjectsGtCsv(objects_gt_path)) {
        if (r.evaluable) by_time_[r.timestamp_us].push_back(r.gt);
      }
    }
  }

  /// Every scan of the sequence, in order (also those that produce no frame).
  void addScan(std::int64_t timestamp_us, const std::vector<LabelledPoint>& points) {
    window_.addScan(timestamp_us, points);
  }

  /// The objects that count in the frame of the last added scan.
  std::vector<GtObject> frame(std::int64_t timestamp_us, const GridBounds& bounds) const {
    if (!from_file_) return window_.objectsFromPoints(bounds);
    const auto it = by_time_.find(timestamp_us);
    return it == by_time_.end() ? std::vector<GtObject>{}
                                : countedObjects(it->second, window_, bounds);
  }

  bool fromFile() const { return from_file_; }
  const GtWindow& window() const { return window_; }

 private:
  GtWindow window_;
  bool from_file_ = false;
  std::map<std::int64_t, std::vector<GtObject>> by_time_;
};

}  // namespace rdogm::eval
