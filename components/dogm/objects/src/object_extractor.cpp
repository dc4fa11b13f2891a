#include "rdogm/dogm/object_extractor.hpp"

#include <algorithm>
#include <cmath>

#include "rdogm/cluster/oriented_box.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/dogm/object_classifier.hpp"

namespace rdogm::dogm {
namespace {
constexpr double kUsToS = 1e-6;
constexpr double kPi = 3.14159265358979323846;
}  // namespace

ObjectExtractor::ObjectExtractor(const ObjectParams& params) : p_(params) {
  p_.validate();
  hp_.min_cluster_size = p_.cluster.min_cluster_size;
  hp_.min_samples = p_.cluster.min_samples;
  hp_.selection = p_.cluster.leaf_selection ? cluster::ClusterSelection::kLeaf
                                            : cluster::ClusterSelection::kExcessOfMass;
  hp_.allow_single_cluster = p_.cluster.allow_single_cluster;
  hp_.root_member_max_distance_m = p_.cluster.root_member_max_distance_m;
  hp_.distance_floor_m = p_.cluster.distance_floor_m;
  hp_.max_points = p_.cluster.max_points;
}

void ObjectExtractor::reset() {
  next_id_ = 1;
  last_frame_us_ = 0;
  tracks_.clear();
  objects_.clear();
  details_.clear();
  stats_ = ExtractionStats{};
}

void ExtractionInput::clear() {
  timestamp_us = 0;
  dynamic_cells = 0;
  points.clear();
  vx_mps.clear();
  vy_mps.clear();
  weight.clear();
  birth_us.clear();
  cell.clear();
  cell_slot.clear();
  cell_p_dynamic.clear();
  cell_doppler.clear();
  occupied_recent.clear();
}

const std::vector<ObjectState>& ObjectExtractor::extract(const DogmFilter& filter,
                                                         std::int64_t timestamp_us) {
  return extract(filter.geometry(), filter.cells(), filter.particles(), timestamp_us,
                 filter.longestScanPeriodS());
}

const std::vector<ObjectState>& ObjectExtractor::extract(const GridGeometry& geom,
                                                         const CellGrid& cells,
                                                         const ParticleSet& particles,
                                                         std::int64_t timestamp_us,
                                                         double scan_period_s) {
  gather(geom, cells, particles, timestamp_us, input_, scan_period_s);
  return finish(input_);
}

void ObjectExtractor::gather(const DogmFilter& filter, std::int64_t timestamp_us,
                             ExtractionInput& out) const {
  gather(filter.geometry(), filter.cells(), filter.particles(), timestamp_us, out,
         filter.longestScanPeriodS());
}

void ObjectExtractor::gather(const GridGeometry& geom, const CellGrid& cells,
                             const ParticleSet& particles, std::int64_t timestamp_us,
                             ExtractionInput& out, double scan_period_s) const {
  out.clear();
  out.geometry = geom;
  out.timestamp_us = timestamp_us;
  out.scan_period_s = scan_period_s;
  // 1. Particles of the dynamic cells (particles are sorted by cell).
  const std::size_t n = particles.size();
  const double min_speed2 = p_.cells.min_cell_speed_mps * p_.cells.min_cell_speed_mps;
  // Cells backed by a recent occupied measurement (cells.max_since_occupied_s): the dynamic mass
  // that particles carry into cells no scan has seen occupied lately (unobserved space, the
  // smear of untested birth velocities) does not make an object.
  const bool backed_rule = p_.cells.max_since_occupied_s > 0.0 && !cells.last_occupied_us.empty();
  const std::int64_t max_since_us = windowUs(p_.cells.max_since_occupied_s, scan_period_s);
  const int reach = static_cast<int>(p_.cells.occupied_radius_m / geom.resolution_m + 1e-9);
  const auto recent = [&](int col, int row) {
    const std::int64_t last = cells.last_occupied_us[static_cast<std::size_t>(row) * geom.width +
                                                     static_cast<std::size_t>(col)];
    return last != CellGrid::kNeverUs && timestamp_us - last <= max_since_us;
  };
  const bool doppler_rule = p_.tracking.doppler_proof_s > 0.0 && !cells.last_occupied_us.empty() &&
                            !cells.last_occupied_vr.empty();
  const std::int64_t doppler_us = windowUs(p_.tracking.doppler_window_s, scan_period_s);
  std::size_t i = 0;
  while (i < n) {
    const std::int32_t c = particles.cell[i];
    const std::size_t e = particles.cellEnd(c);
    bool dynamic = c >= 0 && c < cells.numCells() && cells.argmax(c) == kD &&
                   cells.p_dynamic[c] >= p_.cells.min_p_dynamic;
    if (dynamic && backed_rule) {
      const int col = c % geom.width, row = c / geom.width;
      bool backed = recent(col, row);
      const int y1 = std::min(geom.height - 1, row + reach);
      const int x1 = std::min(geom.width - 1, col + reach);
      for (int y = std::max(0, row - reach); y <= y1 && !backed; ++y) {
        for (int x = std::max(0, col - reach); x <= x1 && !backed; ++x) backed = recent(x, y);
      }
      dynamic = backed;
    }
    bool fast = true;
    if (dynamic && min_speed2 > 0.0) {
      double vx = 0.0, vy = 0.0;
      fast = particles.cellMeanVelocity(c, vx, vy) && vx * vx + vy * vy >= min_speed2;
    }
    if (dynamic && fast) {
      ++out.dynamic_cells;
      const auto slot = static_cast<std::uint32_t>(out.cell_p_dynamic.size());
      out.cell_p_dynamic.push_back(cells.p_dynamic[c]);
      std::uint8_t doppler = 0;
      if (doppler_rule) {
        const auto ci = static_cast<std::size_t>(c);
        const std::int64_t last = cells.last_occupied_us[ci];
        const bool recent_hit = last != CellGrid::kNeverUs && timestamp_us - last <= doppler_us;
        const float vr = cells.last_occupied_vr[ci];
        doppler = static_cast<std::uint8_t>(
            (recent_hit && vr >= p_.tracking.doppler_min_speed_mps ? 1u : 0u) |
            (recent_hit && vr >= p_.tracking.vacate_doppler_min_speed_mps ? 2u : 0u));
      }
      out.cell_doppler.push_back(doppler);
      for (std::size_t k = i; k < e; ++k) {
        out.points.push_back(cluster::Point2{particles.x_m[k], particles.y_m[k]});
        out.vx_mps.push_back(particles.vx_mps[k]);
        out.vy_mps.push_back(particles.vy_mps[k]);
        out.weight.push_back(particles.weight[k]);
        out.birth_us.push_back(particles.birth_us[k]);
        out.cell.push_back(particles.cell[k]);
        out.cell_slot.push_back(slot);
      }
    }
    i = std::max(e, i + 1);
  }
  // 2. Where the vacated proof looks: the cells measured occupied lately, one bit each
  // (kNeverUs is far enough in the past that now − kNeverUs neither overflows nor is recent).
  if (p_.tracking.vacate_window_s > 0.0 && !cells.last_occupied_us.empty()) {
    const std::int64_t since_us = windowUs(p_.tracking.vacate_since_s, scan_period_s);
    const std::int64_t* last = cells.last_occupied_us.data();
    const std::size_t nc = cells.last_occupied_us.size();
    out.occupied_recent.assign((nc + 63) / 64, 0u);
    for (std::size_t w = 0; w < out.occupied_recent.size(); ++w) {
      const std::size_t b0 = w * 64, b1 = std::min(nc, b0 + 64);
      std::uint64_t bits = 0;
      for (std::size_t ci = b0; ci < b1; ++ci) {
        bits |= static_cast<std::uint64_t>(timestamp_us - last[ci] <= since_us) << (ci - b0);
      }
      out.occupied_recent[w] = bits;
    }
  }
}

const std::vector<ObjectState>& ObjectExtractor::finish(const ExtractionInput& in) {
  const GridGeometry& geom = in.geometry;
  const std::int64_t timestamp_us = in.timestamp_us;
  const std::vector<cluster::Point2>& points = in.points;
  stats_ = ExtractionStats{};
  candidates_.clear();
  cand_details_.clear();
  stats_.dynamic_cells = in.dynamic_cells;
  stats_.clustered_particles = points.size();

  if (points.size() >= static_cast<std::size_t>(p_.cluster.min_cluster_size)) {
    // 2. HDBSCAN* over the particle positions, or over the cells weighed by their particles.
    cluster::HdbscanResult res;
    const std::vector<int>* labels = &res.labels;
    const std::vector<double>* probabilities = &res.probabilities;
    if (p_.cluster.unit == ClusterUnit::kCells) {
      // One point per gathered cell (gather gives every cell at least one particle).
      cell_points_.assign(in.cell_p_dynamic.size(), cluster::Point2{0.0, 0.0});
      cell_count_.assign(in.cell_p_dynamic.size(), 0u);
      for (std::size_t k = 0; k < points.size(); ++k) {
        const std::uint32_t slot = in.cell_slot[k];
        cell_points_[slot].x += points[k].x;
        cell_points_[slot].y += points[k].y;
        ++cell_count_[slot];
      }
      for (std::size_t c = 0; c < cell_points_.size(); ++c) {
        cell_points_[c].x /= static_cast<double>(cell_count_[c]);
        cell_points_[c].y /= static_cast<double>(cell_count_[c]);
      }
      res = cluster::hdbscan(cell_points_, cell_count_, hp_);
      point_label_.resize(points.size());
      point_probability_.resize(points.size());
      for (std::size_t k = 0; k < points.size(); ++k) {
        point_label_[k] = res.labels[in.cell_slot[k]];
        point_probability_[k] = res.probabilities[in.cell_slot[k]];
      }
      labels = &point_label_;
      probabilities = &point_probability_;
    } else {
      res = cluster::hdbscan(points, hp_);
    }
    stats_.clusters = static_cast<std::size_t>(res.num_clusters);
    if (clusters_.size() < stats_.clusters) clusters_.resize(stats_.clusters);
    for (std::size_t k = 0; k < stats_.clusters; ++k) {
      Cluster& cl = clusters_[k];
      cl.w = cl.wx = cl.wy = cl.wvx = cl.wvy = cl.wvv = cl.wage_s = cl.sum_pd = 0.0;
      cl.mw = cl.mwvx = cl.mwvy = cl.mwvv = 0.0;
      cl.n = 0;
      cl.doppler = false;
      cl.moving = false;
      cl.last_cell = -1;
      cl.cell_centres.clear();
    }
    // 3. Per cluster: weighted moments, cells.
    for (std::size_t k = 0; k < points.size(); ++k) {
      const int lab = (*labels)[k];
      if (lab < 0 || (*probabilities)[k] < p_.cluster.min_membership) continue;
      Cluster& cl = clusters_[static_cast<std::size_t>(lab)];
      // A zero-weight particle still counts for the shape; a tiny floor keeps the mean defined.
      const double w = std::max(static_cast<double>(in.weight[k]), 1e-12);
      cl.w += w;
      cl.wx += w * points[k].x;
      cl.wy += w * points[k].y;
      cl.wvx += w * in.vx_mps[k];
      cl.wvy += w * in.vy_mps[k];
      cl.wvv += w * (static_cast<double>(in.vx_mps[k]) * in.vx_mps[k] +
                     static_cast<double>(in.vy_mps[k]) * in.vy_mps[k]);
      const double age_s = static_cast<double>(timestamp_us - in.birth_us[k]) * kUsToS;
      cl.wage_s += w * age_s;
      if (age_s >= p_.velocity.min_particle_age_s) {
        cl.mw += w;
        cl.mwvx += w * in.vx_mps[k];
        cl.mwvy += w * in.vy_mps[k];
        cl.mwvv += w * (static_cast<double>(in.vx_mps[k]) * in.vx_mps[k] +
                        static_cast<double>(in.vy_mps[k]) * in.vy_mps[k]);
      }
      ++cl.n;
      const std::int32_t c = in.cell[k];
      if (c != cl.last_cell) {
        cl.last_cell = c;
        cl.sum_pd += in.cell_p_dynamic[in.cell_slot[k]];
        if (!in.cell_doppler.empty()) {
          const std::uint8_t flags = in.cell_doppler[in.cell_slot[k]];
          cl.doppler = cl.doppler || (flags & 1u) != 0;
          cl.moving = cl.moving || (flags & 2u) != 0;
        }
        double cx = 0.0, cy = 0.0;
        geom.cellCenter(c, cx, cy);
        cl.cell_centres.push_back(cluster::Point2{cx, cy});
      }
    }
    // 4. Clusters → object candidates.
    for (std::size_t k = 0; k < stats_.clusters; ++k) {
      Cluster& cl = clusters_[k];
      if (cl.n == 0) continue;
      // Deduplicate cells (a cell split between clusters may reappear non-contiguously).
      std::sort(cl.cell_centres.begin(), cl.cell_centres.end(),
                [](const cluster::Point2& a, const cluster::Point2& b) {
                  return a.x < b.x || (a.x == b.x && a.y < b.y);
                });
      cl.cell_centres.erase(std::unique(cl.cell_centres.begin(), cl.cell_centres.end(),
                                        [](const cluster::Point2& a, const cluster::Point2& b) {
                                          return a.x == b.x && a.y == b.y;
                                        }),
                            cl.cell_centres.end());
      if (static_cast<int>(cl.cell_centres.size()) < p_.filter.min_cells ||
          static_cast<int>(cl.n) < p_.filter.min_particles) {
        ++stats_.dropped_small;
        continue;
      }
      ObjectState o;
      // Velocity from the particles old enough to have been tested (all when none is).
      const bool mature = cl.mw > 0.0;
      o.vx_mps = mature ? cl.mwvx / cl.mw : cl.wvx / cl.w;
      o.vy_mps = mature ? cl.mwvy / cl.mw : cl.wvy / cl.w;
      const double speed = std::hypot(o.vx_mps, o.vy_mps);
      if (speed < p_.filter.min_speed_mps) {
        ++stats_.dropped_slow;
        continue;
      }
      // Oriented box of the cluster's cells (cell centres, grown by one cell).
      const cluster::OrientedBox box = cluster::minAreaRect(cl.cell_centres);
      o.length_m = box.length_m + geom.resolution_m;
      o.width_m = box.width_m + geom.resolution_m;
      if (o.length_m > p_.filter.max_length_m) {
        ++stats_.dropped_long;
        continue;
      }
      ObjectDetail det;
      det.cells = static_cast<std::uint32_t>(cl.cell_centres.size());
      det.mass = cl.w;
      det.mean_age_s = std::max(0.0, cl.wage_s / cl.w);
      // Spread of the same particles around that velocity. The coherence test (spread ratio)
      // judges tested particles only: the tangential velocities of newborn ones are prior draws,
      // wide for every object, so a cluster without tested particles is not judged by it.
      const double var = (mature ? cl.mwvv / cl.mw : cl.wvv / cl.w) - speed * speed;
      det.velocity_std_mps = std::sqrt(std::max(0.0, var) / 2.0);
      det.mean_p_dynamic = cl.sum_pd / static_cast<double>(det.cells);
      det.doppler = cl.doppler;
      det.moving = cl.moving;
      const double ratio = p_.filter.max_velocity_spread_ratio;
      if (det.velocity_std_mps > p_.filter.max_velocity_std_mps ||
          (ratio > 0.0 && mature && det.velocity_std_mps > ratio * speed) ||
          det.mass < p_.filter.min_mass || det.mean_p_dynamic < p_.filter.min_mean_p_dynamic) {
        ++stats_.dropped_incoherent;
        continue;
      }
      o.x_m = cl.wx / cl.w;
      o.y_m = cl.wy / cl.w;
      // Yaw: the box's length axis, turned to point along the motion.
      double yaw = box.yaw_rad;
      if (std::cos(yaw) * o.vx_mps + std::sin(yaw) * o.vy_mps < 0.0) yaw += kPi;
      o.yaw_rad = std::atan2(std::sin(yaw), std::cos(yaw));
      o.num_particles = cl.n;
      // Confidence from particle age and weight (docs/objects.md).
      const double age_s = det.mean_age_s;
      const double age_term = 1.0 - std::exp(-age_s / p_.score.age_tau_s);
      const double mass_term = 1.0 - std::exp(-cl.w / p_.score.mass_tau);
      o.score = std::clamp(p_.score.age_share * age_term + (1.0 - p_.score.age_share) * mass_term,
                           0.0, 1.0);
      candidates_.push_back(o);
      cand_details_.push_back(det);
    }
  }
  associate(in);
  return objects_;
}

bool ObjectExtractor::occupiedNear(const ExtractionInput& in, double x_m, double y_m) const {
  const GridGeometry& g = in.geometry;
  const double r = p_.tracking.vacate_radius_m;
  const int c0 = std::max(0, g.colOf(x_m - r)), c1 = std::min(g.width - 1, g.colOf(x_m + r));
  const int r0 = std::max(0, g.rowOf(y_m - r)), r1 = std::min(g.height - 1, g.rowOf(y_m + r));
  for (int row = r0; row <= r1; ++row) {
    const double dy = g.cellCenterY(row) - y_m;
    for (int col = c0; col <= c1; ++col) {
      const double dx = g.cellCenterX(col) - x_m;
      if (dx * dx + dy * dy > r * r) continue;
      const auto ci = static_cast<std::size_t>(row) * static_cast<std::size_t>(g.width) +
                      static_cast<std::size_t>(col);
      if ((in.occupied_recent[ci >> 6] >> (ci & 63u)) & 1u) return true;
    }
  }
  return false;
}

void ObjectExtractor::associate(const ExtractionInput& in) {
  const std::int64_t timestamp_us = in.timestamp_us;
  const double scan_period_s = in.scan_period_s;
  // Tracks not seen for longer than max_coast_s are gone (their ids are not reused).
  const std::int64_t max_coast_us = windowUs(p_.tracking.max_coast_s, scan_period_s);
  tracks_.erase(
      std::remove_if(tracks_.begin(), tracks_.end(),
                     [&](const Track& t) { return timestamp_us - t.last_us > max_coast_us; }),
      tracks_.end());
  // Greedy one-to-one: (cluster, track) pairs within the gate, nearest first.
  pairs_.clear();
  const double gate2 = p_.tracking.gate_m * p_.tracking.gate_m;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& tr = tracks_[t];
    const double dt_s = static_cast<double>(timestamp_us - tr.last_us) * kUsToS;
    const double px = tr.x_m + tr.vx_mps * dt_s, py = tr.y_m + tr.vy_mps * dt_s;
    for (std::size_t c = 0; c < candidates_.size(); ++c) {
      const double dx = candidates_[c].x_m - px, dy = candidates_[c].y_m - py;
      const double d2 = dx * dx + dy * dy;
      if (d2 < gate2) {
        pairs_.emplace_back(d2, static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(t));
      }
    }
  }
  std::sort(pairs_.begin(), pairs_.end());
  cand_track_.assign(candidates_.size(), -1);
  track_used_.assign(tracks_.size(), 0);
  for (const auto& [d2, c, t] : pairs_) {
    (void)d2;
    if (cand_track_[c] >= 0 || track_used_[t]) continue;
    cand_track_[c] = static_cast<std::int64_t>(t);
    track_used_[t] = 1;
  }
  // The time this frame stands for: since the previous one (0 for the first after a reset).
  const double frame_s = last_frame_us_ > 0 && timestamp_us > last_frame_us_
                             ? static_cast<double>(timestamp_us - last_frame_us_) * kUsToS
                             : 0.0;
  last_frame_us_ = timestamp_us;
  const double tau_s = p_.tracking.extent_tau_s;
  objects_.clear();
  details_.clear();
  for (std::size_t c = 0; c < candidates_.size(); ++c) {
    ObjectState o = candidates_[c];
    const double speed = std::hypot(o.vx_mps, o.vy_mps);
    Track* tr = nullptr;
    if (cand_track_[c] >= 0) {
      tr = &tracks_[static_cast<std::size_t>(cand_track_[c])];
      // EMA with time constant extent_tau_s over the time since the track's last update.
      const double dt_s = static_cast<double>(timestamp_us - tr->last_us) * kUsToS;
      const double a = tau_s > 0.0 ? 1.0 - std::exp(-std::max(0.0, dt_s) / tau_s) : 1.0;
      tr->length_m = (1.0 - a) * tr->length_m + a * o.length_m;
      tr->width_m = (1.0 - a) * tr->width_m + a * o.width_m;
      tr->speed_mps = (1.0 - a) * tr->speed_mps + a * speed;
    } else {
      Track nt;
      nt.id = next_id_++;
      nt.first_us = timestamp_us;
      nt.length_m = o.length_m;
      nt.width_m = o.width_m;
      nt.speed_mps = speed;
      tracks_.push_back(nt);
      track_used_.push_back(1);
      tr = &tracks_.back();
      ++stats_.new_tracks;
    }
    tr->x_m = o.x_m;
    tr->y_m = o.y_m;
    tr->vx_mps = o.vx_mps;
    tr->vy_mps = o.vy_mps;
    tr->last_us = timestamp_us;
    if (cand_details_[c].doppler) tr->doppler_s += frame_s;
    if (cand_details_[c].moving) tr->moving_s += frame_s;
    // Motion proof over the window: the centre must have moved.
    const std::int64_t win_us = windowUs(p_.tracking.motion_window_s, scan_period_s);
    const std::int64_t vac_us =
        in.occupied_recent.empty() ? 0 : windowUs(p_.tracking.vacate_window_s, scan_period_s);
    auto& h = tr->history;
    if (const std::int64_t keep_us = std::max(win_us, vac_us); keep_us > 0) {
      h.push_back(Track::Sample{timestamp_us, o.x_m, o.y_m});
      // Keep exactly one sample at or before now − the longest window, drop older ones.
      std::size_t drop = 0;
      while (drop + 1 < h.size() && h[drop + 1].t_us <= timestamp_us - keep_us) ++drop;
      if (drop > 0) h.erase(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(drop));
    }
    // The newest sample at or before now − w_us (nullptr: the track is younger than w_us).
    const auto reference = [&](std::int64_t w_us) -> const Track::Sample* {
      const Track::Sample* ref = nullptr;
      for (const Track::Sample& smp : h) {
        if (smp.t_us > timestamp_us - w_us) break;
        ref = &smp;
      }
      return ref;
    };
    const double proof_s = p_.tracking.doppler_proof_s;
    const bool doppler_proven = proof_s > 0.0 && tr->doppler_s >= proof_s;
    bool report = true;
    if (win_us > 0) {
      const Track::Sample* ref = reference(win_us);
      if (ref == nullptr) {
        report = p_.tracking.report_unproven || doppler_proven;
        if (!report) ++stats_.unproven;
      } else {
        const double dt_s = static_cast<double>(timestamp_us - ref->t_us) * kUsToS;
        const double moved_mps = std::hypot(o.x_m - ref->x_m, o.y_m - ref->y_m) / dt_s;
        report = moved_mps >=
                 std::max(p_.tracking.motion_min_speed_mps, p_.tracking.motion_min_ratio * speed);
        if (!report) ++stats_.not_moving;
      }
    }
    // Vacated proof of a track without the radar's evidence of motion (latched once passed).
    const bool moving_proven = proof_s > 0.0 && tr->moving_s >= proof_s;
    if (report && vac_us > 0 && !doppler_proven && !moving_proven && !tr->vacated) {
      const Track::Sample* ref = reference(vac_us);
      tr->vacated = ref != nullptr && !occupiedNear(in, ref->x_m, ref->y_m);
      report = tr->vacated || (ref == nullptr && p_.tracking.report_unproven);
      if (!report) ++stats_.not_vacated;
    }
    o.id = tr->id;
    o.age_s = static_cast<double>(timestamp_us - tr->first_us) * kUsToS;
    double len = tr->length_m, wid = tr->width_m;
    if (p_.tracking.keep_max_extent) {
      len = std::max(len, o.length_m);
      wid = std::max(wid, o.width_m);
    }
    o.cls = classifyObject(len, wid, tr->speed_mps, p_.classes);
    if (!report) continue;
    objects_.push_back(o);
    details_.push_back(cand_details_[c]);
  }
}

}  // namespace rdogm::dogm
