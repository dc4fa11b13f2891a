// Which ground truth counts in a frame, and ground truth built from point labels (RadarScenes
// without objects_gt.csv).
//
// A track counts in a frame when it has ≥ 1 labelled detection in the frame's window (the scans
// with frame_time − window_s < t ≤ frame_time, i.e. the last window_s seconds up to and including
// the frame) and its centre is inside the grid; label_id 9, 10 (dropped) and 11 (static) never
// count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "rdogm/cluster/oriented_box.hpp"
#include "rdogm/eval/frame.hpp"

namespace rdogm::eval {

/// One labelled radar detection in the sequence (world) frame.
struct LabelledPoint {
  std::string track_id;  ///< empty: no object
  int label_id = 11;
  double x_m = 0.0;
  double y_m = 0.0;
};

/// Axis-aligned region in the world frame (the grid is axis-aligned with the world frame).
struct GridBounds {
  double min_x_m = -std::numeric_limits<double>::infinity();
  double min_y_m = -std::numeric_limits<double>::infinity();
  double max_x_m = std::numeric_limits<double>::infinity();
  double max_y_m = std::numeric_limits<double>::infinity();

  /// Half-open: min ≤ v < max, like cell indexing.
  bool contains(double x_m, double y_m) const {
    return x_m >= min_x_m && x_m < max_x_m && y_m >= min_y_m && y_m < max_y_m;
  }
  /// The grid of size_x × size_y metres centred on (cx, cy).
  static GridBounds centredOn(double cx_m, double cy_m, double size_x_m, double size_y_m) {
    return GridBounds{cx_m - size_x_m / 2, cy_m - size_y_m / 2, cx_m + size_x_m / 2,
                      cy_m + size_y_m / 2};
  }
};

struct GtWindowConfig {
  double window_s = 0.5;
  /// Velocity from points needs the track's points to span at least this long (else unknown, 0).
  double min_velocity_span_s = 0.1;
  /// false (default, docs/interfaces.md): centre = mean of the window's points. true: the fitted
  /// centre track (below) evaluated at the frame time, removing the ~v·window/2 lag of the mean.
  bool centre_at_frame_time = false;
};

/// A track seen in the current window.
struct WindowTrack {
  std::string track_id;
  int label_id = 0;  ///< of the track's most recent point
  ObjectClass cls = ObjectClass::kCar;
  std::size_t num_points = 0;
  double centre_x_m = 0.0;  ///< mean of the points in the window
  double centre_y_m = 0.0;
  double vx_mps = 0.0;  ///< least-squares slope of position over time (see velocity_known)
  double vy_mps = 0.0;
  bool velocity_known = false;
  double mean_time_s = 0.0;             ///< mean point time relative to the frame (≤ 0)
  std::vector<cluster::Point2> points;  ///< the window's points of this track
};

/// Fed scan by scan (any sensor, non-decreasing timestamps); keeps the labelled object points of
/// the last window_s seconds. O(labelled points in the window) memory.
class GtWindow {
 public:
  explicit GtWindow(GtWindowConfig config = {});

  /// Adds one scan and makes timestamp_us the current frame. Points without a track_id or with a
  /// label_id outside 0..8 are ignored. Throws std::invalid_argument when timestamp_us is earlier
  /// than the previous scan's, or a point is non-finite.
  void addScan(std::int64_t timestamp_us, const std::vector<LabelledPoint>& points);
  void reset();

  std::int64_t frameTimestampUs() const { return frame_us_; }
  const GtWindowConfig& config() const { return config_; }

  /// Tracks with ≥ 1 point in the window, by track_id.
  const std::map<std::string, WindowTrack>& tracks() const { return tracks_; }
  bool contains(const std::string& track_id) const { return tracks_.count(track_id) != 0; }

  /// Ground truth built from the points: one GtObject per track in the window whose centre is
  /// inside `bounds`. Centre per GtWindowConfig; box by gtBoxFromPoints; velocity = the
  /// least-squares slope of the points' positions over their scan times (velocity_known = false and
  /// 0 when the points span less than min_velocity_span_s). Sorted by track_id.
  std::vector<GtObject> objectsFromPoints(const GridBounds& bounds = {}) const;

 private:
  struct StoredPoint {
    std::string track_id;
    int label_id;
    double x_m, y_m;
  };
  struct Scan {
    std::int64_t timestamp_us;
    std::vector<StoredPoint> points;
  };
  void rebuild();

  GtWindowConfig config_;
  std::deque<Scan> scans_;
  std::int64_t frame_us_ = std::numeric_limits<std::int64_t>::min();
  std::map<std::string, WindowTrack> tracks_;
};

/// The box rule of RadarGNN for labelled points: 1 distinct point → 0.5 × 0.5 m at yaw 0; 2
/// distinct (or all collinear) points → their extent × 0.5 m along the segment; ≥ 3 → the
/// minimum-area rotated rectangle. Normalised to length ≥ width. The box centre is the rectangle's
/// centre.
cluster::OrientedBox gtBoxFromPoints(const std::vector<cluster::Point2>& points);

/// Filters objects_gt.csv objects of one frame to those that count: evaluable label (0..8), ≥ 1
/// labelled detection of the same track_id in `window` (whose current frame must be this frame),
/// centre inside `bounds`.
std::vector<GtObject> countedObjects(const std::vector<GtObject>& objects, const GtWindow& window,
                                     const GridBounds& bounds = {});

}  // namespace rdogm::eval
