#include "rdogm/static_map/static_map_builder.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "rdogm/static_map/atomic_file.hpp"

namespace rdogm::static_map {

namespace {

constexpr double kUsPerS = 1e6;
// Tolerance (in voxels) when snapping the height band to voxel boundaries, so that z = 2.0 m at
// 0.2 m is voxel boundary 10 despite 2.0 / 0.2 = 10.000000000000002.
constexpr double kSnapTolerance = 1e-6;
constexpr long kKeyOffset = 32768;  // octomap::OcTree's tree_max_val for depth 16
constexpr long kKeyMax = 65535;

bool toKey(long index, octomap::key_type& key) {
  const long k = index + kKeyOffset;
  if (k < 0 || k > kKeyMax) return false;
  key = static_cast<octomap::key_type>(k);
  return true;
}

}  // namespace

IntegrateStats& IntegrateStats::operator+=(const IntegrateStats& o) {
  cells_static += o.cells_static;
  cells_free += o.cells_free;
  cells_dynamic += o.cells_dynamic;
  cells_outside += o.cells_outside;
  columns_updated += o.columns_updated;
  columns_saturated += o.columns_saturated;
  columns_rate_limited += o.columns_rate_limited;
  voxels_updated += o.voxels_updated;
  return *this;
}

StaticMapBuilder::StaticMapBuilder(const StaticMapParams& params) : params_(params) {
  params_.validate();
  configureTree(params_.map.resolution_m);
}

void StaticMapBuilder::configureTree(double resolution_m) {
  if (!tree_ || tree_->getResolution() != resolution_m) {
    tree_ = std::make_unique<octomap::OcTree>(resolution_m);
  }
  tree_->setProbHit(params_.sensor.prob_hit);
  tree_->setProbMiss(params_.sensor.prob_miss);
  tree_->setClampingThresMin(params_.sensor.clamping_min);
  tree_->setClampingThresMax(params_.sensor.clamping_max);
  tree_->setOccupancyThres(params_.sensor.occupancy_thres);
  const double res = tree_->getResolution();
  const long lo = static_cast<long>(std::floor(params_.map.z_min_m / res + kSnapTolerance));
  long hi = static_cast<long>(std::ceil(params_.map.z_max_m / res - kSnapTolerance)) - 1;
  hi = std::max(hi, lo);  // a band thinner than a voxel is one voxel
  if (!toKey(lo, kz_lo_) || !toKey(hi, kz_hi_)) {
    throw ConfigError(
        "static_map config: key 'map.z_min_m'/'map.z_max_m': height band outside "
        "the OcTree's range at this resolution");
  }
  memo_.clear();
  memo_w_ = memo_h_ = 0;
  memo_grid_res_ = 0.0;
  memo_grid_w_ = memo_grid_h_ = 0;
}

void StaticMapBuilder::resizeMemo(const GridSnapshot& grid) {
  if (!memo_.empty() && grid.resolution_m == memo_grid_res_ && grid.width == memo_grid_w_ &&
      grid.height == memo_grid_h_) {
    return;
  }
  const double res = tree_->getResolution();
  // Columns a window of the grid's size can span, plus slack so one grid never wraps onto itself.
  memo_w_ = static_cast<int>(std::ceil(grid.width * grid.resolution_m / res)) + 2;
  memo_h_ = static_cast<int>(std::ceil(grid.height * grid.resolution_m / res)) + 2;
  memo_.assign(static_cast<std::size_t>(memo_w_) * static_cast<std::size_t>(memo_h_), ColumnMemo{});
  memo_grid_res_ = grid.resolution_m;
  memo_grid_w_ = grid.width;
  memo_grid_h_ = grid.height;
  seq_ = 0;
}

StaticMapBuilder::ColumnMemo& StaticMapBuilder::slot(octomap::key_type kx, octomap::key_type ky) {
  const std::size_t idx =
      static_cast<std::size_t>(kx % memo_w_) +
      static_cast<std::size_t>(ky % memo_h_) * static_cast<std::size_t>(memo_w_);
  ColumnMemo& m = memo_[idx];
  if (!m.valid || m.kx != kx || m.ky != ky) {
    // A world column enters the window: one OcTree search, then it lives in the ring.
    m = ColumnMemo{};
    m.valid = true;
    m.kx = kx;
    m.ky = ky;
    if (const octomap::OcTreeNode* n = tree_->search(octomap::OcTreeKey(kx, ky, kz_lo_))) {
      m.in_tree = true;
      m.log_odds = n->getLogOdds();
    }
  }
  return m;
}

StaticMapBuilder::CellClass StaticMapBuilder::classify(const GridSnapshot& g, std::size_t i) const {
  const float ps = g.p_static[i], pf = g.p_free[i], pd = g.p_dynamic[i], pu = g.p_unknown[i];
  if (ps >= params_.classify.static_min_prob) return kStatic;
  if (pf >= params_.classify.free_min_prob) return kFree;
  if (pd >= ps && pd >= pf && pd >= pu) return kDynamic;
  return kNone;
}

void StaticMapBuilder::touch(octomap::key_type kx, octomap::key_type ky, CellClass c) {
  ColumnMemo& m = slot(kx, ky);
  if (m.seq != seq_) {
    m.seq = seq_;
    m.pending = c;
    touched_.push_back(static_cast<std::uint32_t>(&m - memo_.data()));
  } else {
    // Several cells on one column: static wins, a dynamic cell blocks clearing, then free.
    m.pending = std::max<std::uint8_t>(m.pending, c);
  }
}

void StaticMapBuilder::apply(ColumnMemo& m, std::int64_t t_us, IntegrateStats& stats) {
  if (m.pending == kDynamic) {
    m.static_streak = 0;  // never touches the map, but breaks a static streak
    return;
  }
  const auto min_interval_us =
      static_cast<std::int64_t>(std::llround(params_.update.min_cell_interval_s * kUsPerS));
  if (m.ever_updated) {
    const std::int64_t dt = t_us - m.last_update_us;
    if (dt >= 0 && dt < min_interval_us) {
      ++stats.columns_rate_limited;
      return;
    }
  }
  m.ever_updated = true;
  m.last_update_us = t_us;

  const bool occupied = (m.pending == kStatic);
  if (occupied) {
    ++m.static_streak;
    if (!m.in_tree && m.static_streak < params_.update.min_static_observations) return;
    if (m.in_tree && m.log_odds >= tree_->getClampingThresMaxLog()) {
      ++stats.columns_saturated;
      return;
    }
  } else {
    m.static_streak = 0;
    if (!m.in_tree) return;  // free space is recorded only where the map has something to clear
    if (m.log_odds <= tree_->getClampingThresMinLog()) {
      ++stats.columns_saturated;
      return;
    }
  }
  for (octomap::key_type kz = kz_lo_;; ++kz) {
    const octomap::OcTreeNode* n =
        tree_->updateNode(octomap::OcTreeKey(m.kx, m.ky, kz), occupied, /*lazy_eval=*/false);
    if (kz == kz_lo_ && n != nullptr) m.log_odds = n->getLogOdds();
    ++stats.voxels_updated;
    if (kz == kz_hi_) break;
  }
  m.in_tree = true;
  ++stats.columns_updated;
}

std::string StaticMapBuilder::integrate(const GridSnapshot& g, IntegrateStats& stats) {
  if (g.width <= 0 || g.height <= 0) return "grid has no cells";
  if (!(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m)) return "bad grid resolution";
  if (!std::isfinite(g.origin_x_m) || !std::isfinite(g.origin_y_m)) return "non-finite origin";
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  if (g.p_unknown.size() != n || g.p_free.size() != n || g.p_static.size() != n ||
      g.p_dynamic.size() != n) {
    return "probability arrays do not match width x height";
  }
  resizeMemo(g);
  if (++seq_ == 0) ++seq_;  // 0 marks "never touched"
  touched_.clear();

  const double res = tree_->getResolution();
  const double gres = g.resolution_m;
  // Grid cells no larger than voxels: the column under the cell centre. Finer voxels: every
  // column whose centre lies inside the cell, so the map has no holes.
  const bool cell_per_column = gres <= res * (1.0 + kSnapTolerance);
  for (int row = 0; row < g.height; ++row) {
    const double y0 = g.origin_y_m + row * gres;
    for (int col = 0; col < g.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(g.width) +
                            static_cast<std::size_t>(col);
      const CellClass c = classify(g, i);
      if (c == kNone) continue;
      if (c == kStatic) ++stats.cells_static;
      if (c == kFree) ++stats.cells_free;
      if (c == kDynamic) ++stats.cells_dynamic;
      const double x0 = g.origin_x_m + col * gres;
      if (cell_per_column) {
        octomap::key_type kx = 0, ky = 0;
        if (!toKey(static_cast<long>(std::floor((x0 + 0.5 * gres) / res)), kx) ||
            !toKey(static_cast<long>(std::floor((y0 + 0.5 * gres) / res)), ky)) {
          ++stats.cells_outside;
          continue;
        }
        touch(kx, ky, c);
      } else {
        const long ix0 = static_cast<long>(std::ceil(x0 / res - 0.5));
        const long ix1 = static_cast<long>(std::ceil((x0 + gres) / res - 0.5));
        const long iy0 = static_cast<long>(std::ceil(y0 / res - 0.5));
        const long iy1 = static_cast<long>(std::ceil((y0 + gres) / res - 0.5));
        for (long iy = iy0; iy < iy1; ++iy) {
          for (long ix = ix0; ix < ix1; ++ix) {
            octomap::key_type kx = 0, ky = 0;
            if (!toKey(ix, kx) || !toKey(iy, ky)) {
              ++stats.cells_outside;
              continue;
            }
            touch(kx, ky, c);
          }
        }
      }
    }
  }
  const std::uint64_t before = stats.voxels_updated;
  for (const std::uint32_t idx : touched_) apply(memo_[idx], g.timestamp_us, stats);
  if (stats.voxels_updated != before) ++version_;
  return "";
}

std::string StaticMapBuilder::loadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open '" + path + "'";
  auto loaded = std::make_unique<octomap::OcTree>(params_.map.resolution_m);
  if (!loaded->readBinary(in)) return "'" + path + "' is not a readable OctoMap .bt file";
  tree_ = std::move(loaded);
  configureTree(tree_->getResolution());
  ++version_;
  return "";
}

std::string StaticMapBuilder::serializeFile() const {
  std::ostringstream s(std::ios::binary);
  tree_->writeBinaryConst(s);  // writeBinary() would convert the tree to max-likelihood first
  return s.str();
}

std::vector<std::int8_t> StaticMapBuilder::binaryData() const {
  std::ostringstream s(std::ios::binary);
  tree_->writeBinaryData(s);
  const std::string bytes = s.str();
  std::vector<std::int8_t> out(bytes.size());
  std::copy(bytes.begin(), bytes.end(), reinterpret_cast<char*>(out.data()));
  return out;
}

std::string StaticMapBuilder::saveFile(const std::string& path) const {
  return writeFileAtomic(path, serializeFile());
}

}  // namespace rdogm::static_map
