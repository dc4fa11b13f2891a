// Objects from the dynamic grid (paper IV-A): HDBSCAN* over the particles of the dynamic cells
// (argmax of the four states = dynamic), one object per cluster, frame-to-frame association for
// stable ids and a meaningful age. Pure core: no middleware. World frame, SI units.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

#include "rdogm/cluster/hdbscan.hpp"
#include "rdogm/common/types.hpp"
#include "rdogm/dogm/cell_grid.hpp"
#include "rdogm/dogm/grid_geometry.hpp"
#include "rdogm/dogm/object_params.hpp"
#include "rdogm/dogm/particle_set.hpp"

namespace rdogm::dogm {

class DogmFilter;

/// Per-object detail of the last extract() (parallel to objects()): what the filters saw.
struct ObjectDetail {
  std::uint32_t cells = 0;        ///< distinct grid cells of the cluster
  double mass = 0.0;              ///< summed particle weight (≈ Σ P(dyn) of its cells)
  double mean_age_s = 0.0;        ///< weight-averaged particle age
  double velocity_std_mps = 0.0;  ///< weighted spread of the velocity's particles (RMS per axis)
  double mean_p_dynamic = 0.0;    ///< mean P(dyn) of its cells
  bool doppler = false;  ///< holds a cell with a recent moving detection (tracking.doppler_*)
  /// The same with |range rate| >= tracking.vacate_doppler_min_speed_mps (the vacated proof's
  /// exemption).
  bool moving = false;
};

/// What the last extract() saw (for diagnostics and the evaluation report).
struct ExtractionStats {
  std::size_t dynamic_cells = 0;        ///< cells with particles whose argmax is dynamic
  std::size_t clustered_particles = 0;  ///< particles clustered (with cluster.unit cells: by cell)
  std::size_t clusters = 0;             ///< clusters found
  std::size_t dropped_small = 0;        ///< clusters below filter.min_cells / min_particles
  std::size_t dropped_slow = 0;         ///< clusters below filter.min_speed_mps
  std::size_t dropped_long = 0;         ///< clusters above filter.max_length_m
  std::size_t dropped_incoherent = 0;   ///< clusters above filter.max_velocity_std_mps or
                                        ///< max_velocity_spread_ratio, or below
                                        ///< filter.min_mass / min_mean_p_dynamic
  std::size_t new_tracks = 0;           ///< objects that got a new id this frame
  std::size_t unproven = 0;             ///< clusters not reported: track too young to prove motion
  std::size_t not_moving = 0;           ///< clusters not reported: track centre did not move
  std::size_t not_vacated = 0;  ///< clusters not reported: no Doppler, old place still occupied
};

/// What object extraction needs of one filter state, gathered by ObjectExtractor::gather(): the
/// particles of the dynamic cells (in cell order, as in the ParticleSet), the P(dyn) of their
/// cells, the grid geometry and the scan time. A plain copy, so that the rest of the extraction
/// (ObjectExtractor::finish) can run on another thread while the filter goes on. Reuse one
/// object across frames: clear() keeps the capacity.
struct ExtractionInput {
  GridGeometry geometry;
  std::int64_t timestamp_us = 0;
  /// The longest mean scan period of the radars feeding the filter (DogmFilter::
  /// longestScanPeriodS; 0: not known yet): tracking.min_scan_periods scales the windows by it.
  double scan_period_s = 0.0;
  std::size_t dynamic_cells = 0;  ///< cells gathered
  // per gathered particle
  std::vector<cluster::Point2> points;  ///< world position (x_m, y_m)
  std::vector<float> vx_mps, vy_mps, weight;
  std::vector<std::int64_t> birth_us;
  std::vector<std::int32_t> cell;        ///< grid cell index
  std::vector<std::uint32_t> cell_slot;  ///< index into cell_p_dynamic
  // per gathered cell (ascending cell order)
  std::vector<float> cell_p_dynamic;       ///< P(dyn) of the cell
  /// Recent moving detection: bit 0 |range rate| >= tracking.doppler_min_speed_mps, bit 1 >=
  /// tracking.vacate_doppler_min_speed_mps (both within tracking.doppler_window_s).
  std::vector<std::uint8_t> cell_doppler;
  /// Every grid cell (row-major, one bit each): measured occupied within tracking.vacate_since_s;
  /// empty when the vacated proof is off.
  std::vector<std::uint64_t> occupied_recent;
  void clear();
};

class ObjectExtractor {
 public:
  /// Throws ConfigError when params do not validate.
  explicit ObjectExtractor(const ObjectParams& params);

  /// Objects of the filter's current state at `timestamp_us` (the scan just processed). The
  /// returned reference stays valid until the next extract() or reset().
  const std::vector<ObjectState>& extract(const DogmFilter& filter, std::int64_t timestamp_us);
  /// Same from the parts (tests, or a grid that is not a DogmFilter). `particles` must be sorted
  /// by cell (cellBegin/cellEnd valid) and sized for `geometry`; `scan_period_s` as
  /// ExtractionInput::scan_period_s (0: the windows as written).
  const std::vector<ObjectState>& extract(const GridGeometry& geometry, const CellGrid& cells,
                                          const ParticleSet& particles, std::int64_t timestamp_us,
                                          double scan_period_s = 0.0);

  /// The two halves of extract(): gather() copies what extraction needs of the filter state
  /// into `out` (cheap; const, touches no track state, so it may run while another thread is in
  /// finish() on this extractor); finish() runs the rest (HDBSCAN*, clusters, filters,
  /// association). gather() + finish() give exactly the objects of extract() for the same
  /// sequence of inputs.
  void gather(const DogmFilter& filter, std::int64_t timestamp_us, ExtractionInput& out) const;
  void gather(const GridGeometry& geometry, const CellGrid& cells, const ParticleSet& particles,
              std::int64_t timestamp_us, ExtractionInput& out, double scan_period_s = 0.0) const;
  const std::vector<ObjectState>& finish(const ExtractionInput& in);

  const std::vector<ObjectState>& objects() const { return objects_; }
  const std::vector<ObjectDetail>& details() const { return details_; }
  const ExtractionStats& lastStats() const { return stats_; }
  const ObjectParams& params() const { return p_; }
  /// Forgets every track (ids start again at 1).
  void reset();

 private:
  struct Cluster {
    double w = 0.0, wx = 0.0, wy = 0.0, wvx = 0.0, wvy = 0.0, wvv = 0.0, wage_s = 0.0;
    double mw = 0.0, mwvx = 0.0, mwvy = 0.0, mwvv = 0.0;  ///< tested particles (velocity)
    double sum_pd = 0.0;
    bool doppler = false;
    bool moving = false;
    std::uint32_t n = 0;
    std::int32_t last_cell = -1;
    std::vector<cluster::Point2> cell_centres;
  };
  struct Track {
    std::uint32_t id = 0;
    double x_m = 0.0, y_m = 0.0, vx_mps = 0.0, vy_mps = 0.0;
    std::int64_t first_us = 0, last_us = 0;
    double length_m = 0.0, width_m = 0.0, speed_mps = 0.0;  ///< smoothed (class rule)
    struct Sample {
      std::int64_t t_us;
      double x_m, y_m;
    };
    std::vector<Sample> history;  ///< centres over the longest proof window (oldest first)
    double doppler_s = 0.0;       ///< frame time during which its cluster had ObjectDetail::doppler
    double moving_s = 0.0;        ///< the same for ObjectDetail::moving
    bool vacated = false;         ///< passed the vacated proof once (tracking.vacate_*)
  };
  void associate(const ExtractionInput& in);
  /// Whether a cell within tracking.vacate_radius_m of (x_m, y_m) is set in in.occupied_recent.
  bool occupiedNear(const ExtractionInput& in, double x_m, double y_m) const;
  /// A look-back window of w_s (0: rule off) widened to tracking.min_scan_periods scan periods.
  double window(double w_s, double scan_period_s) const {
    return w_s > 0.0 ? std::max(w_s, p_.tracking.min_scan_periods * scan_period_s) : 0.0;
  }
  /// The same in microseconds.
  std::int64_t windowUs(double w_s, double scan_period_s) const {
    return static_cast<std::int64_t>(std::llround(window(w_s, scan_period_s) / 1e-6));
  }

  ObjectParams p_;
  cluster::HdbscanParams hp_;
  std::uint32_t next_id_ = 1;
  std::int64_t last_frame_us_ = 0;  ///< time of the previous frame (0: none since reset)
  std::vector<Track> tracks_;
  std::vector<ObjectState> objects_;
  std::vector<ObjectDetail> details_;
  std::vector<ObjectDetail> cand_details_;
  ExtractionStats stats_;
  // scratch, reused every frame
  ExtractionInput input_;  ///< of extract()
  std::vector<Cluster> clusters_;
  std::vector<cluster::Point2> cell_points_;  ///< cluster.unit cells: one per gathered cell
  std::vector<std::uint32_t> cell_count_;     ///< its particles (the point's weight)
  std::vector<int> point_label_;              ///< per particle: its cell's label
  std::vector<double> point_probability_;
  std::vector<ObjectState> candidates_;
  std::vector<std::int64_t> cand_track_;
  std::vector<std::uint8_t> track_used_;
  std::vector<std::tuple<double, std::uint32_t, std::uint32_t>> pairs_;
};

}  // namespace rdogm::dogm
