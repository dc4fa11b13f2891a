#include "rdogm/dogm/dogm_filter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include "cell_kernels.hpp"
#include "rdogm/common/frames.hpp"
#include "rdogm/dogm/probability.hpp"
#include "state_block.hpp"

namespace rdogm::dogm {

const char* statusName(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::kOk:
      return "ok";
    case UpdateStatus::kEmptyScan:
      return "empty_scan";
    case UpdateStatus::kResetTimeJump:
      return "reset_time_jump";
    case UpdateStatus::kSkippedTimeBackwards:
      return "skipped_time_backwards";
    case UpdateStatus::kSkippedInvalid:
      return "skipped_invalid";
  }
  return "unknown";
}

namespace {

bool finite(double v) { return std::isfinite(v); }

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point& t) {
  const Clock::time_point now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

// Returns an empty string when the mounting can be used, else the problem.
std::string checkMount(const SensorMount& m) {
  if (!finite(m.x_m) || !finite(m.y_m) || !finite(m.yaw_rad)) return "sensor pose not finite";
  if (!(m.fov_half_rad > 0.0 && m.fov_half_rad <= kPi)) return "sensor fov_half_rad not in (0, pi]";
  if (!(m.min_range_m >= 0.0) || !(m.max_range_m > m.min_range_m) || !finite(m.max_range_m)) {
    return "sensor range limits invalid (need 0 <= min_range_m < max_range_m)";
  }
  if (!(m.azimuth_std_rad >= 0.0 && finite(m.azimuth_std_rad)) ||
      !(m.range_std_m >= 0.0 && finite(m.range_std_m)) ||
      !(m.range_rate_std_mps >= 0.0 && finite(m.range_rate_std_mps))) {
    return "sensor uncertainties must be finite and >= 0";
  }
  return {};
}

/// Calls f(dc, dr, index) for every cell of the grid within Chebyshev radius `rad` of `cell`
/// (offsets in cells); stops and returns true as soon as f does.
template <class F>
bool anyCellAround(const GridGeometry& g, std::int32_t cell, int rad, F&& f) {
  const int c0 = g.colOfIndex(cell), r0 = g.rowOfIndex(cell);
  for (int dr = -rad; dr <= rad; ++dr) {
    const int row = r0 + dr;
    if (row < 0 || row >= g.height) continue;
    for (int dc = -rad; dc <= rad; ++dc) {
      const int col = c0 + dc;
      if (col < 0 || col >= g.width) continue;
      if (f(dc, dr, static_cast<std::size_t>(row) * g.width + col)) return true;
    }
  }
  return false;
}

}  // namespace

// compute.threads 2: predict() of a scan on a second thread while the calling thread prepares the
// detections and computes the ISM. The two touch disjoint state: predict() writes the cells, the
// particles, the generator and its own scratch; the detection side and the ISM write dets_,
// det_index_, meas_ and the ISM's buffers; both only read the parameters and the geometry (set by
// followEgo() before the start). So the result is that of one thread, bit for bit.
class DogmFilter::PredictWorker {
 public:
  explicit PredictWorker(DogmFilter& f) : f_(f), thread_([this] { loop(); }) {}
  ~PredictWorker() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  void start(double dt_s, int dcol, int drow) {
    {
      std::lock_guard<std::mutex> lock(m_);
      dt_s_ = dt_s;
      dcol_ = dcol;
      drow_ = drow;
      pending_ = true;
    }
    cv_.notify_all();
  }
  /// Waits for the prediction started last; returns its time (ms). Rethrows what it threw.
  double wait() {
    std::unique_lock<std::mutex> lock(m_);
    cv_.wait(lock, [this] { return !pending_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    return ms_;
  }

 private:
  void loop() {
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      cv_.wait(lock, [this] { return pending_ || stop_; });
      if (stop_) return;
      const double dt_s = dt_s_;
      const int dcol = dcol_, drow = drow_;
      lock.unlock();
      const Clock::time_point t0 = Clock::now();
      std::exception_ptr error;
      try {
        f_.predict(dt_s, dcol, drow);
      } catch (...) {
        error = std::current_exception();
      }
      const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      lock.lock();
      ms_ = ms;
      error_ = error;
      pending_ = false;
      cv_.notify_all();
    }
  }

  DogmFilter& f_;
  std::mutex m_;
  std::condition_variable cv_;
  bool pending_ = false, stop_ = false;
  double dt_s_ = 0.0, ms_ = 0.0;
  int dcol_ = 0, drow_ = 0;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts after the members above exist
};

DogmFilter::~DogmFilter() = default;

DogmFilter::DogmFilter(const DogmParams& params, std::uint64_t seed)
    : p_(params),
      seed_(seed),
      rng_(seed),
      fov_ism_(params.ism),
      ray_ism_(params.ism),
      state_model_(params.state),
      correction_(params.correction),
      dynablox_(params.dynablox),
      prediction_(params.prediction) {
  p_.validate();
  const int n = p_.gridCells();
  geom_.width = n;
  geom_.height = n;
  geom_.resolution_m = p_.grid.resolution_m;
  cells_.resize(n, n);
  // Times of the last occupied measurement: the occupied hold and the object extraction's
  // backed-cell rule (objects.yaml cells.max_since_occupied_s) read them, in both modes.
  cells_.enableOccupiedHold();
  particles_.resetIndex(n * n);
  touched_.assign(static_cast<std::size_t>(n) * n, 0);
  meas_.reserve(static_cast<std::size_t>(n) * n);
  converted_flag_.assign(static_cast<std::size_t>(n) * n, 0);
  reset();
  block_ = std::make_unique<block::Scratch>();
  if (p_.compute.threads >= 2) worker_ = std::make_unique<PredictWorker>(*this);
}

void DogmFilter::reset() {
  rng_.reseed(seed_);
  initialized_ = false;
  last_t_us_ = 0;
  last_sensor_id_ = 0;
  last_ego_ = EgoState{};
  clocks_.clear();
  cells_.fillUnknown();
  particles_.resetIndex(geom_.numCells());
  meas_.clear();
  dets_.clear();
  offset_col_ = offset_row_ = 0;
  anchor_x_m_ = anchor_y_m_ = 0.0;
  geom_.origin_x_m = -0.5 * geom_.width * geom_.resolution_m;
  geom_.origin_y_m = -0.5 * geom_.height * geom_.resolution_m;
}

double DogmFilter::noteScan(int id, std::int64_t t_us) {
  auto it = std::find_if(clocks_.begin(), clocks_.end(),
                         [id](const SensorClock& k) { return k.id == id; });
  const auto gap_us = static_cast<double>(p_.time.max_gap_s) * 1e6;
  if (it != clocks_.end() &&
      static_cast<double>(t_us) - static_cast<double>(it->last_us) > gap_us) {
    *it = SensorClock{id, t_us, t_us, 1u};  // silent longer than time.max_gap_s: measured anew
    return 0.0;
  }
  if (it == clocks_.end()) {
    // Radars silent for longer than time.max_gap_s are forgotten: the table holds the radars of
    // the last max_gap_s, however many sensor ids a stream brings.
    clocks_.erase(
        std::remove_if(clocks_.begin(), clocks_.end(),
                       [&](const SensorClock& k) {
                         return static_cast<double>(t_us) - static_cast<double>(k.last_us) > gap_us;
                       }),
        clocks_.end());
    clocks_.push_back(SensorClock{id, t_us, t_us, 1u});
    return 0.0;
  }
  if (t_us > it->last_us) {  // a repeated time stamp is no new scan of this radar
    const std::int64_t dt_us = t_us - it->last_us;
    if (it->min_dt_us == 0 || dt_us < it->min_dt_us) it->min_dt_us = dt_us;
    it->last_us = t_us;
    ++it->scans;
  }
  if (it->scans < 2) return 0.0;
  const double span_s =
      (static_cast<double>(it->last_us) - static_cast<double>(it->first_us)) * 1e-6;
  return static_cast<double>(it->scans - 1) / span_s;
}

double DogmFilter::nominalRate(int id) const {
  for (const SensorClock& k : clocks_) {
    // Two intervals at least: one dropped scan among the first two does not set the rate.
    if (k.id == id) return k.scans >= 3 ? 1e6 / static_cast<double>(k.min_dt_us) : 0.0;
  }
  return 0.0;
}

double DogmFilter::longestScanPeriodS() const {
  const double gap_us = p_.time.max_gap_s * 1e6;
  double longest = 0.0;
  for (const SensorClock& k : clocks_) {
    if (k.scans < 2) continue;
    if (static_cast<double>(last_t_us_) - static_cast<double>(k.last_us) > gap_us) continue;
    const double period_s =
        (static_cast<double>(k.last_us) - static_cast<double>(k.first_us)) * 1e-6 / (k.scans - 1);
    longest = std::max(longest, period_s);
  }
  return longest;
}

void DogmFilter::initAt(const EgoState& ego) {
  anchor_x_m_ = ego.x_m - 0.5 * geom_.width * geom_.resolution_m;
  anchor_y_m_ = ego.y_m - 0.5 * geom_.height * geom_.resolution_m;
  offset_col_ = offset_row_ = 0;
  geom_.origin_x_m = anchor_x_m_;
  geom_.origin_y_m = anchor_y_m_;
  cells_.fillUnknown();
  particles_.resetIndex(geom_.numCells());
  initialized_ = true;
}

void DogmFilter::followEgo(const EgoState& ego, int& dcol, int& drow) {
  const double res = geom_.resolution_m;
  // Offsets from the absolute ego position: rounding never accumulates, the sub-cell remainder is
  // kept exactly and the origin stays on the lattice anchor + k * resolution.
  const long long oc = std::llround((ego.x_m - anchor_x_m_) / res - 0.5 * geom_.width);
  const long long orow = std::llround((ego.y_m - anchor_y_m_) / res - 0.5 * geom_.height);
  long long dc = oc - offset_col_;
  long long dr = orow - offset_row_;
  // Hysteresis (grid.recentre_cells, 1 = always within half a cell of the centre): fewer shifts.
  const long long th = p_.grid.recentre_cells;
  if (std::llabs(dc) < th && std::llabs(dr) < th) {
    dc = dr = 0;
  }
  offset_col_ += dc;
  offset_row_ += dr;
  geom_.origin_x_m = anchor_x_m_ + static_cast<double>(offset_col_) * res;
  geom_.origin_y_m = anchor_y_m_ + static_cast<double>(offset_row_) * res;
  const long long lim = std::max(geom_.width, geom_.height);
  dcol = static_cast<int>(std::clamp(dc, -lim, lim));
  drow = static_cast<int>(std::clamp(dr, -lim, lim));
}

void DogmFilter::predict(double dt_s, int dcol, int drow) {
  const auto& pp = p_.particles;
  // Eq. 17 in cells without particles: no velocity information, P(v != 0) = P(v = 0) = 0.
  const OccupancyPrediction::Decay decay = prediction_.decay(dt_s);
  const Matrix4 m0 = prediction_.transition(decay, 0.0, 0.0);
  const float uf = static_cast<float>(m0[kU][kF]), us = static_cast<float>(m0[kU][kS]),
              ud = static_cast<float>(m0[kU][kD]);
  float* pu = cells_.p_unknown.data();
  float* pf = cells_.p_free.data();
  float* ps = cells_.p_static.data();
  float* pd = cells_.p_dynamic.data();
  // The cells with particles keep their state for their own transition below; all others decay
  // in one branch-free (vectorisable) pass over the four arrays.
  const std::vector<std::int32_t>& occ = particles_.occupiedCells();
  saved_state_.resize(4 * occ.size());
  for (std::size_t k = 0; k < occ.size(); ++k) {
    const std::int32_t c = occ[k];
    saved_state_[4 * k + 0] = pu[c];
    saved_state_[4 * k + 1] = pf[c];
    saved_state_[4 * k + 2] = ps[c];
    saved_state_[4 * k + 3] = pd[c];
  }
  // The grid follows the ego vehicle (whole cells). The shift is fused with the eq. 17 pass: one
  // read and one write of the four arrays instead of two of each.
  if (dcol != 0 || drow != 0) {
    if (dt_s > 0.0) {
      cells_.decayAndShift(uf, us, ud, dcol, drow);
    } else {
      cells_.shift(dcol, drow);
    }
  } else if (dt_s > 0.0) {
    cells_.decay(uf, us, ud);
  }
  // The shift swaps the cell buffers: take the pointers again.
  pu = cells_.p_unknown.data();
  pf = cells_.p_free.data();
  ps = cells_.p_static.data();
  pd = cells_.p_dynamic.data();
  const int w = geom_.width, h = geom_.height;
  // Cells with particles: P(v != 0) from their mean velocity; the dynamic mass moves with them.
  prev_particle_cells_.clear();
  const std::size_t n = particles_.size();
  for (std::size_t slot = 0; slot < occ.size(); ++slot) {
    const std::int32_t c = occ[slot];
    const std::size_t b = particles_.cellBegin(c), e = particles_.cellEnd(c);
    double vx = 0.0, vy = 0.0;
    particles_.cellMeanVelocity(c, vx, vy);
    const double pm = correction_.pMoving(fastHypot(vx, vy));
    const State4 x = {saved_state_[4 * slot], saved_state_[4 * slot + 1],
                      saved_state_[4 * slot + 2], saved_state_[4 * slot + 3]};
    const double pm_s =
        p_.prediction.moving_share_of_occupancy ? OccupancyPrediction::movingShare(pm, x) : pm;
    const Matrix4 m = prediction_.transition(decay, pm_s, 1.0 - pm);
    const State4 y = OccupancyPrediction::apply(m, x);
    double wsum = 0.0;
    for (std::size_t k = b; k < e; ++k) wsum += particles_.weight[k];
    if (wsum > 0.0) {
      const float scale = static_cast<float>(y[kD] / wsum);
      for (std::size_t k = b; k < e; ++k) particles_.weight[k] *= scale;
    } else {
      const float w = static_cast<float>(y[kD] / static_cast<double>(e - b));
      for (std::size_t k = b; k < e; ++k) particles_.weight[k] = w;
    }
    prev_particle_cells_.push_back(c);
    // The cell's place after the shift (a cell that left the grid has no state to keep).
    const int col = c % w - dcol, row = c / w - drow;
    if (col < 0 || row < 0 || col >= w || row >= h) continue;
    const int cn = row * w + col;
    pu[cn] = static_cast<float>(y[kU]);
    pf[cn] = static_cast<float>(y[kF]);
    ps[cn] = static_cast<float>(y[kS]);
    pd[cn] = 0.0f;  // carried by the particles now
  }
  // Constant-velocity motion (world frame).
  moveParticles(dt_s, pp.position_noise_m_per_sqrt_s, pp.velocity_noise_mps_per_sqrt_s,
                pp.max_speed_mps, rng_, n, particles_.x_m.data(), particles_.y_m.data(),
                particles_.vx_mps.data(), particles_.vy_mps.data());
  // Particles leaving the grid are dropped.
  for (std::size_t k = 0; k < n; ++k) {
    particles_.cell[k] = geom_.cellIndex(particles_.x_m[k], particles_.y_m[k]);
  }
  particles_.sortByCell();
  // Predicted dynamic occupancy: the weights arriving in a cell; the rest of the cell is scaled
  // to fill 1, or a vacated part becomes unknown.
  const double cap = 1.0 - 3.0 * p_.time.min_state_probability;
  const std::size_t n2 = particles_.size();
  std::size_t i = 0;
  while (i < n2) {
    const std::int32_t c = particles_.cell[i];
    const std::size_t e = particles_.cellEnd(c);
    double din = 0.0;
    for (std::size_t k = i; k < e; ++k) din += particles_.weight[k];
    double dyn = din + pd[c];  // orphan dynamic mass of the cell joins its particles
    if (dyn > cap) dyn = cap;
    if (din > 0.0) {
      const float scale = static_cast<float>(dyn / din);
      for (std::size_t k = i; k < e; ++k) particles_.weight[k] *= scale;
    } else {
      const float w = static_cast<float>(dyn / static_cast<double>(e - i));
      for (std::size_t k = i; k < e; ++k) particles_.weight[k] = w;
    }
    const double others = static_cast<double>(pu[c]) + pf[c] + ps[c];
    if (others + dyn > 1.0 && others > 0.0) {
      const double s = (1.0 - dyn) / others;
      pu[c] = static_cast<float>(pu[c] * s);
      pf[c] = static_cast<float>(pf[c] * s);
      ps[c] = static_cast<float>(ps[c] * s);
    } else {
      pu[c] = static_cast<float>(pu[c] + std::max(0.0, 1.0 - others - dyn));
    }
    pd[c] = static_cast<float>(dyn);
    touched_[c] = 1;
    i = e;
  }
  // Cells the particles left: their dynamic part is no longer known.
  for (const std::int32_t old_c : prev_particle_cells_) {
    const int col = old_c % w - dcol;
    const int row = old_c / w - drow;
    if (col < 0 || row < 0 || col >= w || row >= h) continue;
    const int c = row * w + col;
    if (touched_[c]) continue;
    const double sum = static_cast<double>(pu[c]) + pf[c] + ps[c] + pd[c];
    pu[c] = static_cast<float>(pu[c] + std::max(0.0, 1.0 - sum));
  }
  i = 0;
  while (i < n2) {
    const std::int32_t c = particles_.cell[i];
    touched_[c] = 0;
    i = particles_.cellEnd(c);
  }
}

void DogmFilter::prepareDetections(const RadarScanData& scan, const SensorPose& pose,
                                   UpdateResult& r) {
  dets_.clear();
  decim_idx_.clear();
  const auto& in = scan.detections;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Detection& d = in[i];
    if (!finite(d.x_m) || !finite(d.y_m) || !finite(d.range_rate_compensated_mps) ||
        !finite(d.rcs_dbsm)) {
      ++r.detections_rejected;
      continue;
    }
    decim_idx_.push_back(static_cast<std::uint32_t>(i));
  }
  const std::size_t nv = decim_idx_.size();
  const std::size_t cap = p_.time.max_detections;
  const std::size_t keep = std::min(nv, cap);
  r.detections_decimated = nv - keep;
  dets_.reserve(keep);
  const bool multipath = p_.multipath.static_p_min > 0.0;
  const bool partners = multipath && p_.multipath.partner_radius_m > 0.0;
  const auto moving = [&](const Detection& d) {
    return std::fabs(d.range_rate_compensated_mps) >= p_.state.vr_threshold_mps;
  };
  mp_x_.clear();
  mp_y_.clear();
  if (partners) {
    for (std::size_t k = 0; k < keep; ++k) {
      const std::size_t src = (keep == nv) ? k : (k * nv) / keep;
      const Detection& d = in[decim_idx_[src]];
      if (!moving(d)) continue;
      double xw = 0.0, yw = 0.0;
      vehicleToWorld(scan.ego, d.x_m, d.y_m, xw, yw);
      mp_x_.push_back(xw);
      mp_y_.push_back(yw);
    }
  }
  for (std::size_t k = 0; k < keep; ++k) {
    // Deterministic, evenly spread selection when the scan is too large.
    const std::size_t src = (keep == nv) ? k : (k * nv) / keep;
    const Detection& d = in[decim_idx_[src]];
    double xw = 0.0, yw = 0.0;
    vehicleToWorld(scan.ego, d.x_m, d.y_m, xw, yw);
    const double rx = xw - pose.x_m, ry = yw - pose.y_m;
    const double range = fastHypot(rx, ry);
    if (multipath && moving(d)) {
      if (isMirrorGhost(pose, xw, yw, rx, ry, range, partners)) {
        ++r.detections_multipath;
        continue;
      }
    }
    const double az = wrapPi(std::atan2(ry, rx) - pose.yaw_rad);
    dets_.push(xw, yw, static_cast<float>(range), static_cast<float>(az),
               static_cast<float>(d.range_rate_compensated_mps), static_cast<float>(d.rcs_dbsm));
  }
  if (p_.state.rcs_weighting) {
    CellStateModel::normaliseRcs(dets_.rcs_dbsm.data(), dets_.size(), dets_.rcs_norm.data());
  }
  r.detections_used = dets_.size();
}

bool DogmFilter::isMirrorGhost(const SensorPose& pose, double xw, double yw, double rx, double ry,
                               double range, bool partners) const {
  const double reach = range - p_.multipath.margin_m;
  if (!(reach > 0.0)) return false;
  const double ux = rx / range, uy = ry / range;
  const double step = 0.5 * geom_.resolution_m;  // every cell the line of sight crosses
  const auto p_min = static_cast<float>(p_.multipath.static_p_min);
  std::int32_t last = -1;
  bool in_surface = false;
  for (double s = step; s <= reach; s += step) {
    const std::int32_t c = geom_.cellIndex(pose.x_m + ux * s, pose.y_m + uy * s);
    if (c < 0 || c == last) continue;
    last = c;
    const bool is_static = cells_.p_static[static_cast<std::size_t>(c)] >= p_min;
    // Each static surface the line of sight enters may be the mirror (a parked car or a pole in
    // front of the wall is not).
    if (is_static && !in_surface && (!partners || hasMirrorPartner(c, xw, yw, rx, ry))) {
      return true;
    }
    in_surface = is_static;
  }
  return false;
}

bool DogmFilter::hasMirrorPartner(std::int32_t cell, double xw, double yw, double los_x,
                                  double los_y) const {
  // The surface: centroid and principal axis of the static cells around the crossing.
  const auto p_min = static_cast<float>(p_.multipath.static_p_min);
  const int rad = static_cast<int>(std::floor(p_.multipath.surface_radius_m / geom_.resolution_m));
  int cnt = 0;
  double n = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  anyCellAround(geom_, cell, rad, [&](int dc, int dr, std::size_t c) {
    const float ps = cells_.p_static[c];
    if (ps < p_min) return false;
    // Weighed by how clearly static: the core of the wall over the edges of its footprint.
    const double w = (ps - p_min) / (1.0 - p_min + 1e-6);
    const double x = dc * geom_.resolution_m, y = dr * geom_.resolution_m;
    cnt += 1;
    n += w;
    sx += w * x;
    sy += w * y;
    sxx += w * x * x;
    syy += w * y * y;
    sxy += w * x * y;
    return false;
  });
  double cx = 0.0, cy = 0.0;
  geom_.cellCenter(cell, cx, cy);
  // Normal of the surface: the minor axis of the cells' covariance; a surface too small to have
  // an axis (fewer than three cells) faces the sensor.
  double nx = los_x, ny = los_y;
  if (cnt >= 3 && n > 0.0) {
    const double mx = sx / n, my = sy / n;
    const double a = sxx / n - mx * mx, b = sxy / n - mx * my, d = syy / n - my * my;
    cx += mx;
    cy += my;
    const double lmin = 0.5 * (a + d) - std::sqrt(0.25 * (a - d) * (a - d) + b * b);
    // (a - lmin, b) and (b, d - lmin) are both orthogonal to the minor eigenvector.
    const double e1x = a - lmin, e1y = b, e2x = b, e2y = d - lmin;
    const bool use1 = e1x * e1x + e1y * e1y >= e2x * e2x + e2y * e2y;
    const double tx = use1 ? e1x : e2x, ty = use1 ? e1y : e2y;  // the major axis
    if (tx * tx + ty * ty > 1e-12) {
      nx = -ty;
      ny = tx;
    }
  }
  const double nn = fastHypot(nx, ny);
  if (!(nn > 0.0)) return false;
  nx /= nn;
  ny /= nn;
  // A surface met at a grazing angle is no mirror: its "image" of a mover near the line of sight
  // is the mover itself, seen a little further along the ray (its own cells partner it).
  const double los_n = fastHypot(los_x, los_y);
  if (los_n > 0.0 &&
      std::fabs(los_x * nx + los_y * ny) / los_n < std::sin(p_.multipath.min_grazing_angle_rad)) {
    return false;
  }
  const double off = (xw - cx) * nx + (yw - cy) * ny;
  const double gx = xw - 2.0 * off * nx, gy = yw - 2.0 * off * ny;  // the mirror image
  const double r2 = p_.multipath.partner_radius_m * p_.multipath.partner_radius_m;
  // A partner stands on the sensor's side of the surface: the ghost's own past cells, behind it,
  // and a mover just behind a small obstacle, whose mirror image lies near itself, are none.
  const auto inFront = [&](double x, double y) {
    return ((x - cx) * nx + (y - cy) * ny) * off < 0.0;
  };
  for (std::size_t i = 0; i < mp_x_.size(); ++i) {
    const double dx = mp_x_[i] - gx, dy = mp_y_[i] - gy;
    if (dx * dx + dy * dy <= r2 && inFront(mp_x_[i], mp_y_[i])) return true;
  }
  // ... or of a cell the grid holds dynamic: the object, tracked from earlier scans, that this
  // scan saw only in the mirror (its direct path blocked, or its range rate near zero).
  const int pr = static_cast<int>(std::ceil(p_.multipath.partner_radius_m / geom_.resolution_m));
  const auto pd_min = static_cast<float>(p_.multipath.partner_p_dynamic);
  const std::int32_t g = geom_.cellIndex(gx, gy);
  if (g < 0) return false;
  double gcx = 0.0, gcy = 0.0;
  geom_.cellCenter(g, gcx, gcy);
  return anyCellAround(geom_, g, pr, [&](int dc, int dr, std::size_t c) {
    const double ex = dc * geom_.resolution_m, ey = dr * geom_.resolution_m;
    return ex * ex + ey * ey <= r2 && inFront(gcx + ex, gcy + ey) && cells_.p_dynamic[c] >= pd_min;
  });
}

void DogmFilter::updateParticleWeights(const SensorPose& pose, double /*vr_std_mps*/) {
  if (dets_.size() == 0) return;
  const auto& pp = p_.particles;
  const double sigma_d = p_.state.sigma_d_m;
  const double gate = pp.weight_gate_m;
  const std::size_t n = particles_.size();
  std::size_t i = 0;
  while (i < n) {
    const std::int32_t c = particles_.cell[i];
    const std::size_t e = particles_.cellEnd(c);
    double cx = 0.0, cy = 0.0, dist = 0.0;
    geom_.cellCenter(c, cx, cy);
    // The cell's nearest detection (decided per cell, so all particles of a cell see the same
    // measurement); d_p is each particle's own distance to it.
    const int j = det_index_.nearest(cx, cy, gate, dist);
    if (j >= 0) {
      const double xd = dets_.x_m[j], yd = dets_.y_m[j];
      const double vr = dets_.vr_mps[j];
      for (std::size_t k = i; k < e; ++k) {
        const double px = particles_.x_m[k], py = particles_.y_m[k];
        const double d_p = fastHypot(px - xd, py - yd);
        const double lx = px - pose.x_m, ly = py - pose.y_m;
        const double ln = fastHypot(lx, ly);
        if (!(ln > 0.0)) continue;
        const double r_p = (particles_.vx_mps[k] * lx + particles_.vy_mps[k] * ly) / ln;
        const double f_r = rangeRatePdf(r_p - vr, pp.range_rate_sigma_mps);
        const double f_d = distancePdf(d_p, sigma_d);
        particles_.weight[k] =
            static_cast<float>(particleWeightEq16(f_d, f_r, pp.epsilon, particles_.weight[k]));
      }
    }
    i = e;
  }
}

bool DogmFilter::fitVelocity(const SensorPose& pose, int j, double vr_std_mps) {
  // Every point of a rigid, translating object has v_r = u . v (u: unit line of sight), so the
  // range rates of one object seen under different azimuths determine v; the tangential part is
  // the slope of v_r over the azimuth. Least squares over the moving detections near j whose
  // range rate is close to j's (same object), 2x2 normal equations.
  constexpr double kSameObjectMps = 3.0;  // range rates of one object differ by less over 2 m
  const auto& pp = p_.particles;
  const double vr_j = dets_.vr_mps[j];
  const double thr = p_.state.vr_threshold_mps;
  double a11 = 0.0, a12 = 0.0, a22 = 0.0, b1 = 0.0, b2 = 0.0;
  int n = 0;
  det_index_.forEachWithin(dets_.x_m[j], dets_.y_m[j], pp.birth_fit_radius_m, [&](int i, double) {
    const double vr = dets_.vr_mps[i];
    if (std::fabs(vr) < thr || std::fabs(vr - vr_j) > kSameObjectMps) return;
    const double lx = dets_.x_m[i] - pose.x_m, ly = dets_.y_m[i] - pose.y_m;
    const double ln = fastHypot(lx, ly);
    if (!(ln > 0.0)) return;
    const double ux = lx / ln, uy = ly / ln;
    a11 += ux * ux;
    a12 += ux * uy;
    a22 += uy * uy;
    b1 += ux * vr;
    b2 += uy * vr;
    ++n;
  });
  if (n < 3) return false;
  const double det = a11 * a22 - a12 * a12;
  if (!(det > 0.0)) return false;
  // Smaller eigenvalue of A: the information along the tangential direction.
  const double tr = a11 + a22;
  const double lmin = 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4.0 * det)));
  const double sr = std::max(vr_std_mps, 0.05);
  if (!(lmin > 0.0)) return false;
  const double sigma_t = sr / std::sqrt(lmin);
  if (!(sigma_t <= pp.birth_fit_max_sigma_mps)) return false;
  const double vx = (a22 * b1 - a12 * b2) / det, vy = (a11 * b2 - a12 * b1) / det;
  if (!(vx * vx + vy * vy <= pp.max_speed_mps * pp.max_speed_mps)) return false;
  fit_vx_[j] = static_cast<float>(vx);
  fit_vy_[j] = static_cast<float>(vy);
  fit_sigma_[j] = static_cast<float>(sigma_t);
  return true;
}

void DogmFilter::birthParticles(const SensorPose& pose, std::int64_t t_us, double vr_std_mps,
                                UpdateResult& r) {
  const auto& pp = p_.particles;
  const double res = geom_.resolution_m;
  const std::size_t nb = static_cast<std::size_t>(pp.birth_per_cell);
  const bool fit = pp.birth_fit_share > 0.0 && pp.range_rate_sampling;
  if (fit) {
    fit_state_.assign(dets_.size(), 0);
    fit_vx_.resize(dets_.size());
    fit_vy_.resize(dets_.size());
    fit_sigma_.resize(dets_.size());
  }
  const std::size_t nb_fit =
      fit ? static_cast<std::size_t>(std::lround(pp.birth_fit_share * static_cast<double>(nb))) : 0;
  for (std::size_t k = 0; k < meas_.size(); ++k) {
    if (meas_.cls[k] != MeasClass::kOccupied) continue;
    if (meas_.dist_m[k] > pp.birth_max_distance_m) continue;
    const int c = meas_.cell[k];
    if (!birthDynamic(cells_.p_unknown[c], cells_.p_free[c], cells_.p_static[c],
                      cells_.p_dynamic[c])) {
      continue;
    }
    const std::uint32_t existing = particles_.cellCount(c);
    if (prev_dynamic_[k] && existing > 0) continue;  // not newly dynamic
    if (particles_.size() + nb > pp.max_particles) {
      r.births_refused += nb;
      continue;
    }
    const int det = meas_.det[k];
    float w0 = static_cast<float>(cells_.p_dynamic[c] / static_cast<double>(nb));
    if (existing > 0) {
      double s = 0.0;
      for (std::uint32_t q = particles_.cellBegin(c); q < particles_.cellEnd(c); ++q) {
        s += particles_.weight[q];
      }
      if (s > 0.0) w0 = static_cast<float>(s / existing);
    }
    const double x0 = geom_.origin_x_m + geom_.colOfIndex(c) * res;
    const double y0 = geom_.origin_y_m + geom_.rowOfIndex(c) * res;
    // Radar-Dynablox finds objects slow enough to stay in a cell for T_static cycles.
    const double vmax = converted_flag_[c]
                            ? std::min(pp.max_speed_mps, p_.dynablox.birth_max_speed_mps)
                            : pp.max_speed_mps;
    bool fitted = false;
    if (nb_fit > 0 && det >= 0 && !converted_flag_[c]) {
      if (fit_state_[det] == 0) fit_state_[det] = fitVelocity(pose, det, vr_std_mps) ? 1 : 2;
      fitted = fit_state_[det] == 1;
    }
    for (std::size_t b = 0; b < nb; ++b) {
      const double x = x0 + rng_.uniform() * res;
      const double y = y0 + rng_.uniform() * res;
      double vx = 0.0, vy = 0.0;
      birthVelocity(pose, x, y, det, vmax, fitted && b < nb_fit, vx, vy);
      particles_.push(x, y, static_cast<float>(vx), static_cast<float>(vy), w0, t_us, c);
    }
    r.particles_born += nb;
  }
}

void DogmFilter::birthVelocity(const SensorPose& pose, double x, double y, int det, double vmax,
                               bool use_fit, double& vx, double& vy) {
  const auto& pp = p_.particles;
  if (pp.range_rate_sampling && det >= 0) {
    // Radial component from the nearest detection's range rate, tangential free, |v| <= vmax.
    double lx = x - pose.x_m, ly = y - pose.y_m;
    const double ln = fastHypot(lx, ly);
    if (ln > 0.0) {
      lx /= ln;
      ly /= ln;
    } else {
      lx = 1.0;
      ly = 0.0;
    }
    double vr = dets_.vr_mps[det] + pp.range_rate_sigma_mps * rng_.normal();
    vr = std::clamp(vr, -vmax, vmax);
    const double vt_max = std::sqrt(std::max(0.0, vmax * vmax - vr * vr));
    double vt = 0.0;
    if (use_fit) {
      // Tangential part of the fitted velocity at this particle's line of sight, spread by
      // the fit's uncertainty (at least the radial birth spread).
      const double st = std::max(static_cast<double>(fit_sigma_[det]), pp.range_rate_sigma_mps);
      vt = -fit_vx_[det] * ly + fit_vy_[det] * lx + st * rng_.normal();
      vt = std::clamp(vt, -vt_max, vt_max);
    } else {
      const double vt_prior = pp.birth_tangential_max_mps > 0.0
                                  ? std::min(vt_max, pp.birth_tangential_max_mps)
                                  : vt_max;
      vt = rng_.uniform(-vt_prior, vt_prior);
    }
    vx = vr * lx - vt * ly;
    vy = vr * ly + vt * lx;
  } else {
    do {  // uniform in the disc of radius vmax
      vx = rng_.uniform(-vmax, vmax);
      vy = rng_.uniform(-vmax, vmax);
    } while (vx * vx + vy * vy > vmax * vmax);
  }
}

// particles: global_budget (HSBOF [4], in the persistent / new-born form of Nuss et al. [7]).
// The updated dynamic mass of a measured occupied cell is split into a new-born part (all of it
// where no particle predicted into the cell, else a share set by global_birth_probability and the
// predicted mass) and a persistent part, which the particles that predicted into the cell share
// (their weights scale with it: the occupancy likelihood). global_birth_share * global_budget new
// particles are spread over the cells in proportion to their new-born mass (systematic draw), with
// velocities from the prior; then global_budget particles are drawn from the whole set in
// proportion to weight, and each cell's particles share its dynamic mass.
void DogmFilter::globalParticleStep(const SensorPose& pose, std::int64_t t_us, UpdateResult& r) {
  const auto& pp = p_.particles;
  const double res = geom_.resolution_m;
  const float* pd = cells_.p_dynamic.data();
  birth_cells_.clear();
  birth_mass_.clear();
  birth_det_.clear();
  double birth_total = 0.0;
  const double p_b = pp.global_birth_probability;
  for (std::size_t k = 0; k < meas_.size(); ++k) {
    const std::int32_t c = meas_.cell[k];
    const double pred = prior_pd_[k], post = pd[c];
    const std::uint32_t cnt = particles_.cellCount(c);
    // New-born share of the updated dynamic mass (Nuss et al. [7], eq. of rho_b): all of it in a
    // cell without particles, a share p_B (1 - pred) / (pred + p_B (1 - pred)) otherwise.
    double born = 0.0;
    if (meas_.cls[k] == MeasClass::kOccupied) {
      born = cnt == 0 ? post : p_b * post * (1.0 - pred) / (pred + p_b * (1.0 - pred));
    }
    if (cnt > 0) {
      // The persistent particles take the rest: their weights scale with the updated dynamic mass
      // of the cell they predicted into (its occupancy likelihood).
      double s = 0.0;
      for (std::uint32_t q = particles_.cellBegin(c); q < particles_.cellEnd(c); ++q) {
        s += particles_.weight[q];
      }
      if (s > 0.0) {
        const float scale = static_cast<float>((post - born) / s);
        for (std::uint32_t q = particles_.cellBegin(c); q < particles_.cellEnd(c); ++q) {
          particles_.weight[q] *= scale;
        }
      }
    }
    if (!(born > 0.0)) continue;
    birth_cells_.push_back(c);
    birth_mass_.push_back(static_cast<float>(born));
    birth_det_.push_back(meas_.det[k]);
    birth_total += born;
  }
  const std::size_t n_birth = static_cast<std::size_t>(
      std::lround(pp.global_birth_share * static_cast<double>(pp.global_budget)));
  if (n_birth > 0 && birth_total > 0.0) {
    // Systematic draw of the n_birth cells: counts in proportion to the new-born mass.
    const double step = birth_total / static_cast<double>(n_birth);
    double target = rng_.uniform() * step, cum = 0.0;
    for (std::size_t b = 0; b < birth_cells_.size(); ++b) {
      cum += birth_mass_[b];
      std::size_t count = 0;
      while (target < cum && count < n_birth) {
        ++count;
        target += step;
      }
      if (count == 0) continue;
      const std::int32_t c = birth_cells_[b];
      const float w = static_cast<float>(birth_mass_[b] / static_cast<double>(count));
      const double x0 = geom_.origin_x_m + geom_.colOfIndex(c) * res;
      const double y0 = geom_.origin_y_m + geom_.rowOfIndex(c) * res;
      for (std::size_t q = 0; q < count; ++q) {
        const double x = x0 + rng_.uniform() * res;
        const double y = y0 + rng_.uniform() * res;
        double vx = 0.0, vy = 0.0;
        birthVelocity(pose, x, y, birth_det_[b], pp.global_birth_max_speed_mps, false, vx, vy);
        particles_.push(x, y, static_cast<float>(vx), static_cast<float>(vy), w, t_us, c);
      }
      r.particles_born += count;
    }
  }
  particles_.resampleGlobal(pd, pp.global_budget, rng_);
}

// Steps 2) and 3) for every measured cell: eqs. 5-12, the occupied hold, eq. 14, the grid update
// and Radar-Dynablox (the kernels of CellStateModel::compute, StateCorrection::apply, updateGrid
// and FalseStaticDetector::apply, in that order per cell), in blocks of block::kSize cells whose
// arithmetic runs four cells at a time (state_block.hpp). No step reads another cell's state that
// an earlier step of this pass writes (the Dynablox neighbour rule writes only the free history,
// which only Dynablox reads), so the result is that of one pass per step over the measurement
// grid.
void DogmFilter::stateStep(const SensorPose& pose, std::int64_t t_us, double vr_std_mps,
                           double ego_speed_mps, UpdateResult& r) {
  state_model_.prepare(dets_, vr_std_mps);
  const float* det_p_moving = state_model_.detPMoving();
  // Radars miss targets: within state.occupied_hold_s of a scan that measured a cell occupied, a
  // scan (of any sensor) that finds the cell free says that it missed the object, not that the
  // object left. The free mass becomes unknown (no evidence); the occupied cells are stamped (also
  // without the hold: the object extraction reads the times).
  const bool hold = p_.state.occupied_hold_s > 0.0;
  const std::uint64_t hold_us = static_cast<std::uint64_t>(p_.state.occupied_hold_s * 1e6);
  std::int64_t* last = cells_.last_occupied_us.data();
  float* last_vr = cells_.last_occupied_vr.data();
  const bool correct = p_.correction.enabled, dynablox = p_.dynablox.enabled;
  // With the ego standing the radar keeps one view of a cell: implicit free space there is history.
  const bool implicit_is_history =
      std::fabs(ego_speed_mps) < p_.dynablox.implicit_free_counts_below_mps;
  const double min_p = p_.time.min_state_probability;
  const double to_unknown = p_.state.conflict_to_unknown;
  float* pu = cells_.p_unknown.data();
  float* pf = cells_.p_free.data();
  float* ps = cells_.p_static.data();
  float* pd = cells_.p_dynamic.data();
  block::Scratch& s = *block_;
  std::size_t held = 0, corrected = 0, converted = 0;
  const std::size_t n = meas_.size();
  prev_dynamic_.resize(n);
  prior_pd_.resize(n);
  for (std::size_t k0 = 0; k0 < n; k0 += block::kSize) {
    const int nb = static_cast<int>(std::min<std::size_t>(block::kSize, n - k0));
    block::gather(p_.state, meas_, k0, nb, det_p_moving, dets_, cells_, s);  // eqs. 5-6, prior
    block::masses(p_.state, meas_, k0, nb, s);                               // eqs. 7-12
    for (int i = 0; i < nb; ++i) {
      const std::size_t k = k0 + static_cast<std::size_t>(i);
      const std::int32_t c = meas_.cell[k];
      if (meas_.cls[k] == MeasClass::kOccupied) {
        last[c] = t_us;
        const int j = meas_.det[k];
        last_vr[c] = j >= 0 ? std::fabs(dets_.vr_mps[static_cast<std::size_t>(j)]) : 0.0f;
      } else if (hold && meas_.m_f[k] > 0.0f && last[c] != CellGrid::kNeverUs &&
                 // t_us >= last[c] (earlier timestamps are refused): exact as unsigned
                 static_cast<std::uint64_t>(t_us) - static_cast<std::uint64_t>(last[c]) <=
                     hold_us) {
        meas_.m_u[k] += meas_.m_f[k];
        meas_.m_f[k] = 0.0f;
        // Not an observation either: Radar-Dynablox counts only cycles that observed the cell,
        // and a held cell would otherwise count as static for the whole hold (one clutter return).
        meas_.cls[k] = MeasClass::kUnknown;
        ++held;
      }
      prev_dynamic_[k] = birthDynamic(s.pu[i], s.pf[i], s.ps[i], s.pd[i]) ? 1 : 0;
      prior_pd_[k] = s.pd[i];
      if (correct &&
          kernel::correctCell(p_.correction, meas_, k, particles_, &dets_, pose.x_m, pose.y_m)) {
        ++corrected;
      }
      if (evidence_power_ > 1.0) {
        const float u = meas_.m_u[k];
        if (u > 0.0f && u < 1.0f) {
          const auto u2 = static_cast<float>(std::pow(static_cast<double>(u), evidence_power_));
          const float g = (1.0f - u2) / (1.0f - u);
          meas_.m_f[k] *= g;
          meas_.m_s[k] *= g;
          meas_.m_d[k] *= g;
          // As every measured vector: the four sum to 1 (U may round to -1e-7; the grid update
          // floors and renormalises every state).
          meas_.m_u[k] = 1.0f - meas_.m_f[k] - meas_.m_s[k] - meas_.m_d[k];
        }
      }
    }
    block::combine(meas_, k0, nb, s, min_p, to_unknown,
                   p_.state.free_to_dynamic);  // the grid update
    for (int i = 0; i < nb; ++i) {
      const std::size_t k = k0 + static_cast<std::size_t>(i);
      const std::int32_t c = meas_.cell[k];
      pu[c] = s.pu[i];
      pf[c] = s.pf[i];
      ps[c] = s.ps[i];
      pd[c] = s.pd[i];
      if (dynablox && meas_.cls[k] != MeasClass::kUnknown &&
          dynablox_.observe(cells_, c, meas_.implicit[k] != 0 && !implicit_is_history)) {
        ++converted;
        converted_.push_back(c);
      }
    }
  }
  r.held_cells = held;
  if (correct) r.corrected_cells = corrected;
  if (dynablox) r.false_static_cells = converted;
}

UpdateResult DogmFilter::update(const RadarScanData& scan) {
  UpdateResult r;
  const Clock::time_point t_start = Clock::now();
  Clock::time_point t_step = t_start;
  const EgoState& ego = scan.ego;
  if (!finite(ego.x_m) || !finite(ego.y_m) || !finite(ego.yaw_rad)) {
    r.status = UpdateStatus::kSkippedInvalid;
    r.message = "ego pose not finite; scan skipped";
    r.num_particles = particles_.size();
    return r;
  }
  // A finite pose far beyond any Earth-fixed frame: particle positions there sum to infinity in
  // the object extractor's cell means, and 0.2 m cells are no longer exact in a double.
  const double max_coord = p_.grid.max_ego_coordinate_m;
  if (!(std::fabs(ego.x_m) <= max_coord) || !(std::fabs(ego.y_m) <= max_coord)) {
    std::ostringstream s;
    s << "ego position (" << ego.x_m << ", " << ego.y_m << ") m beyond grid.max_ego_coordinate_m ("
      << max_coord << " m); scan skipped";
    r.status = UpdateStatus::kSkippedInvalid;
    r.message = s.str();
    r.num_particles = particles_.size();
    return r;
  }
  const std::string bad_mount = checkMount(scan.sensor);
  if (!bad_mount.empty()) {
    r.status = UpdateStatus::kSkippedInvalid;
    r.message = bad_mount + "; scan skipped";
    r.num_particles = particles_.size();
    return r;
  }
  const std::int64_t t = scan.timestamp_us;
  bool was_reset = false;
  double dt_s = 0.0;
  if (!initialized_) {
    initAt(ego);
  } else {
    if (t < last_t_us_) {
      std::ostringstream s;
      s << "timestamp " << t << " us is before the last used " << last_t_us_ << " us; scan skipped";
      r.status = UpdateStatus::kSkippedTimeBackwards;
      r.message = s.str();
      r.num_particles = particles_.size();
      return r;
    }
    dt_s = (static_cast<double>(t) - static_cast<double>(last_t_us_)) * 1e-6;  // no overflow
    if (dt_s > p_.time.max_gap_s) {
      std::ostringstream s;
      s << "time jump of " << dt_s << " s (> time.max_gap_s = " << p_.time.max_gap_s
        << " s): filter reset at " << t << " us";
      r.message = s.str();
      reset();
      initAt(ego);
      was_reset = true;
      dt_s = 0.0;
    }
  }
  r.dt_s = dt_s;
  r.scan_rate_hz = noteScan(scan.sensor.id, t);
  dynablox_.setScanRate(r.scan_rate_hz);

  // 5) prediction to the scan time (eq. 17, particle motion), grid following the ego; with
  // compute.threads 2 on the worker, beside the detections and the ISM below.
  int dcol = 0, drow = 0;
  followEgo(ego, dcol, drow);
  // Measurements in the world frame (eqs. 1, 4, 10-11), before the prediction starts: the
  // multipath test reads the grid as the last update left it (in both thread modes).
  const SensorPose pose = sensorWorldPose(ego, scan.sensor);
  const Clock::time_point t_detections = Clock::now();
  prepareDetections(scan, pose, r);
  // Step times: the detections count with the ISM (in both thread modes), not the prediction.
  const double detections_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - t_detections).count();
  // Should the detection side throw (allocation failure), the prediction is waited for first.
  struct WaitOnUnwind {
    PredictWorker* w;
    ~WaitOnUnwind() {
      if (!w) return;
      try {
        w->wait();
      } catch (...) {  // the first exception is the one that propagates
      }
    }
  } wait_on_unwind{nullptr};
  if (worker_) {
    worker_->start(dt_s, dcol, drow);
    wait_on_unwind.w = worker_.get();
  } else {
    predict(dt_s, dcol, drow);
    r.time.predict_ms = msSince(t_step) - detections_ms;
  }

  const double extent = geom_.width * geom_.resolution_m;
  det_index_.build(dets_, geom_.origin_x_m, geom_.origin_y_m, extent,
                   std::max(1.0, p_.ism.distance_gate_m));

  // 1) measurement cells (eqs. 2-3)
  if (p_.ism.type == IsmType::kRadarFov) {
    fov_ism_.compute(geom_, pose, scan.sensor, dets_, det_index_, meas_);
  } else {
    ray_ism_.compute(geom_, pose, scan.sensor, dets_, meas_);
  }
  r.measured_cells = meas_.size();
  if (worker_) {
    wait_on_unwind.w = nullptr;
    r.time.predict_ms = worker_->wait();
  }
  r.time.ism_ms = msSince(t_step) + (worker_ ? 0.0 : detections_ms);
  // 2) cell states (eqs. 5-12), 3) measurement grid correction (eq. 14), Bayesian update, false
  // static detection: one pass over the measured cells
  converted_.clear();
  // The radar's rate from its shortest scan interval: a dropped scan does not make it a slow radar.
  const double ref_hz = p_.state.evidence_reference_rate_hz;
  const double rate_hz = ref_hz > 0.0 ? nominalRate(scan.sensor.id) : 0.0;
  evidence_power_ = rate_hz > 0.0 && rate_hz < ref_hz ? ref_hz / rate_hz : 1.0;
  stateStep(pose, t, scan.sensor.range_rate_std_mps, scan.ego.vx_mps, r);
  for (const std::int32_t c : converted_) converted_flag_[c] = 1;
  r.time.state_ms = msSince(t_step);
  // 4) particle weights (eq. 16; without range-rate sampling the occupancy likelihood alone,
  // which the normalisation to the cell's mass applies), births, normalisation and resampling
  if (p_.particles.range_rate_sampling) updateParticleWeights(pose, scan.sensor.range_rate_std_mps);
  if (p_.particles.scheme == ParticleScheme::kGlobalBudget) {
    globalParticleStep(pose, t, r);
  } else {
    birthParticles(pose, t, scan.sensor.range_rate_std_mps, r);
    particles_.sortAndResample(cells_.p_dynamic.data(), p_.particles.max_per_cell,
                               p_.particles.min_cell_dynamic, rng_);
  }
  for (const std::int32_t c : converted_) converted_flag_[c] = 0;

  r.time.particles_ms = msSince(t_step);
  r.time.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_start).count();
  last_t_us_ = t;
  last_sensor_id_ = scan.sensor.id;
  last_ego_ = ego;
  r.num_particles = particles_.size();
  if (was_reset) {
    r.status = UpdateStatus::kResetTimeJump;
  } else if (dets_.size() == 0) {
    r.status = UpdateStatus::kEmptyScan;
    if (r.detections_rejected > 0) r.message = "no finite detection in the scan";
  } else {
    r.status = UpdateStatus::kOk;
  }
  return r;
}

void DogmFilter::snapshot(GridSnapshot& out) const {
  out.timestamp_us = last_t_us_;
  out.sensor_id = last_sensor_id_;
  out.width = geom_.width;
  out.height = geom_.height;
  out.resolution_m = geom_.resolution_m;
  out.origin_x_m = geom_.origin_x_m;
  out.origin_y_m = geom_.origin_y_m;
  out.ego = last_ego_;
  out.p_unknown.assign(cells_.p_unknown.begin(), cells_.p_unknown.end());
  out.p_free.assign(cells_.p_free.begin(), cells_.p_free.end());
  out.p_static.assign(cells_.p_static.begin(), cells_.p_static.end());
  out.p_dynamic.assign(cells_.p_dynamic.begin(), cells_.p_dynamic.end());
  out.vel_cells.clear();
  out.mean_vx.clear();
  out.mean_vy.clear();
  out.var_vx.clear();
  out.var_vy.clear();
  out.cov_vxy.clear();
  const std::size_t n = particles_.size();
  std::size_t i = 0;
  while (i < n) {
    const std::int32_t c = particles_.cell[i];
    const std::size_t e = particles_.cellEnd(c);
    double sw = 0.0, sx = 0.0, sy = 0.0;
    for (std::size_t k = i; k < e; ++k) {
      sw += particles_.weight[k];
      sx += particles_.weight[k] * particles_.vx_mps[k];
      sy += particles_.weight[k] * particles_.vy_mps[k];
    }
    if (sw > 0.0) {
      const double mx = sx / sw, my = sy / sw;
      double vxx = 0.0, vyy = 0.0, vxy = 0.0;
      for (std::size_t k = i; k < e; ++k) {
        const double dx = particles_.vx_mps[k] - mx, dy = particles_.vy_mps[k] - my;
        vxx += particles_.weight[k] * dx * dx;
        vyy += particles_.weight[k] * dy * dy;
        vxy += particles_.weight[k] * dx * dy;
      }
      out.vel_cells.push_back(static_cast<std::uint32_t>(c));
      out.mean_vx.push_back(static_cast<float>(mx));
      out.mean_vy.push_back(static_cast<float>(my));
      out.var_vx.push_back(static_cast<float>(vxx / sw));
      out.var_vy.push_back(static_cast<float>(vyy / sw));
      out.cov_vxy.push_back(static_cast<float>(vxy / sw));
    }
    i = e;
  }
  out.num_particles = static_cast<std::uint32_t>(n);
}

}  // namespace rdogm::dogm
