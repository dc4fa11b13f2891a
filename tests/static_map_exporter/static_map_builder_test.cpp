// Core tests of StaticMapBuilder (no DDS): what enters the map, what clears it, what never touches
// it, what an integration costs, and that the written file reads back to the same tree.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "grid_helpers.hpp"
#include "rdogm/static_map/static_map_builder.hpp"

namespace {

using rdogm::GridSnapshot;
using rdogm::static_map::IntegrateStats;
using rdogm::static_map::StaticMapBuilder;
using rdogm::static_map::StaticMapParams;
using rdogm::test::CellState;

constexpr double kRes = 0.2;
constexpr int kCells = 200;            // 40 m x 40 m window
constexpr std::int64_t kDtUs = 50000;  // 20 Hz grids
constexpr double kRange_m = 18.0;      // cells observed around the ego vehicle
constexpr float kConfident = 0.9f;

StaticMapParams defaults() {
  return StaticMapParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/static_map.yaml");
}

std::string tmpPath(const std::string& name) {
  return "/tmp/rdogm_static_map_" + std::to_string(::getpid()) + "_" + name;
}

// --- scenario: a wall along x, seen while driving past it ---------------------------------------
struct WallScene {
  double wall_y_m = 8.0;
  double x0_m = 5.0, x1_m = 25.0;
  bool onWall(double x, double y) const {
    return x >= x0_m && x < x1_m && y >= wall_y_m && y < wall_y_m + kRes;
  }
};

/// Ego drives along y = 0 from x = 0 to 30 m at 10 m/s. Wall cells are static (a detection miss
/// leaves 10 % of them unknown per grid), cells between the ego and the wall are free.
void driveAlongWall(StaticMapBuilder& b, const WallScene& w, std::mt19937& rng,
                    IntegrateStats& total, int* grids = nullptr) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double speed_mps = 10.0;
  const int n = static_cast<int>(30.0 / speed_mps / (kDtUs * 1e-6));
  for (int k = 0; k < n; ++k) {
    const double ex = speed_mps * k * kDtUs * 1e-6;
    GridSnapshot g = rdogm::test::makeEgoGrid(kCells, kRes, ex, 0.0, k * kDtUs);
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        const double x = rdogm::test::cellCentreX(g, col), y = rdogm::test::cellCentreY(g, row);
        if (std::hypot(x - ex, y) > kRange_m) continue;
        if (w.onWall(x, y)) {
          if (u(rng) < 0.9) rdogm::test::setCell(g, col, row, CellState::kStatic, 0.85f);
        } else if (y < w.wall_y_m) {
          rdogm::test::setCell(g, col, row, CellState::kFree, kConfident);
        }
      }
    }
    ASSERT_EQ(b.integrate(g, total), "");
  }
  if (grids) *grids = n;
}

double wallRecall(const octomap::OcTree& t, const WallScene& w, const StaticMapParams& p) {
  int hit = 0, all = 0;
  for (double x = w.x0_m + 0.5 * kRes; x < w.x1_m; x += kRes) {
    ++all;
    hit += rdogm::test::columnOccupied(t, x, w.wall_y_m + 0.5 * kRes, p.map.z_min_m, p.map.z_max_m);
  }
  return static_cast<double>(hit) / all;
}

/// Occupied leaves whose centre is not on the wall.
int occupiedOffWall(const octomap::OcTree& t, const WallScene& w) {
  int n = 0;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    if (t.isNodeOccupied(*it) && !w.onWall(it.getX(), it.getY())) ++n;
  }
  return n;
}

TEST(StaticMapBuilder, WallSeenOverManyGridsBecomesOccupiedVoxelsAlongTheWall) {
  const StaticMapParams p = defaults();
  StaticMapBuilder b(p);
  std::mt19937 rng(1);
  IntegrateStats total;
  int grids = 0;
  driveAlongWall(b, WallScene{}, rng, total, &grids);
  const double recall = wallRecall(b.tree(), WallScene{}, p);
  const int off = occupiedOffWall(b.tree(), WallScene{});
  std::printf(
      "[ numbers  ] wall: recall %.4f of %d wall cells over %d grids, %d occupied voxels "
      "off the wall, %zu nodes, %llu columns written\n",
      recall, static_cast<int>((25.0 - 5.0) / kRes), grids, off, b.nodes(),
      static_cast<unsigned long long>(total.columns_updated));
  EXPECT_GE(recall, 0.95);
  EXPECT_EQ(off, 0);
  // A wall is a wall in 3-D: voxels over the whole height band, none above or below it.
  EXPECT_TRUE(rdogm::test::columnOccupied(b.tree(), 15.1, 8.1, 0.0, 2.0));
  EXPECT_EQ(b.tree().search(15.1, 8.1, 2.1), nullptr);
  EXPECT_EQ(b.tree().search(15.1, 8.1, -0.1), nullptr);
}

TEST(StaticMapBuilder, FinerVoxelsThanGridCellsStillCoverTheWall) {
  StaticMapParams p = defaults();
  p.map.resolution_m = 0.1;
  StaticMapBuilder b(p);
  std::mt19937 rng(2);
  IntegrateStats total;
  driveAlongWall(b, WallScene{}, rng, total);
  int hit = 0, all = 0;
  for (double x = 5.05; x < 25.0; x += 0.1) {
    for (double y : {8.05, 8.15}) {
      ++all;
      hit += rdogm::test::columnOccupied(b.tree(), x, y, 0.0, 2.0);
    }
  }
  std::printf("[ numbers  ] wall at 0.1 m voxels from 0.2 m cells: recall %.4f\n",
              static_cast<double>(hit) / all);
  EXPECT_GE(static_cast<double>(hit) / all, 0.95);
}

// --- scenario: a vehicle crossing through free space -------------------------------------------
struct CrossingResult {
  double contamination = 0.0;
  int path_cells = 0;
};

/// Ego parked at the origin; a 4.5 m x 1.8 m car crosses at y = 10 m from x = -15 to 15 m at
/// 30 km/h. Its cells are dynamic, except that `false_static` of them per grid look static (the
/// DOGM's false statics at a newly seen object); everything else in range is free.
CrossingResult crossVehicle(const StaticMapParams& p, double false_static, unsigned seed) {
  StaticMapBuilder b(p);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double speed_mps = 30.0 / 3.6, len = 4.5, wid = 1.8, cy = 10.0;
  std::vector<char> path(static_cast<std::size_t>(kCells) * kCells, 0);
  IntegrateStats total;
  GridSnapshot g;
  const int n = static_cast<int>(30.0 / speed_mps / (kDtUs * 1e-6));
  for (int k = 0; k <= n; ++k) {
    const double cx = -15.0 + speed_mps * k * kDtUs * 1e-6;
    g = rdogm::test::makeEgoGrid(kCells, kRes, 0.0, 0.0, k * kDtUs);
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        const double x = rdogm::test::cellCentreX(g, col), y = rdogm::test::cellCentreY(g, row);
        if (std::hypot(x, y) > kRange_m) continue;
        if (std::abs(x - cx) <= 0.5 * len && std::abs(y - cy) <= 0.5 * wid) {
          path[static_cast<std::size_t>(row) * kCells + col] = 1;
          if (u(rng) < false_static) {
            rdogm::test::setCell(g, col, row, CellState::kStatic, 0.75f);
          } else {
            rdogm::test::setCell(g, col, row, CellState::kDynamic, 0.8f);
          }
        } else {
          rdogm::test::setCell(g, col, row, CellState::kFree, kConfident);
        }
      }
    }
    EXPECT_EQ(b.integrate(g, total), "");
  }
  CrossingResult r;
  int dirty = 0;
  for (int row = 0; row < kCells; ++row) {
    for (int col = 0; col < kCells; ++col) {
      if (!path[static_cast<std::size_t>(row) * kCells + col]) continue;
      ++r.path_cells;
      dirty += rdogm::test::columnAnyOccupied(b.tree(), rdogm::test::cellCentreX(g, col),
                                              rdogm::test::cellCentreY(g, row), p.map.z_min_m,
                                              p.map.z_max_m);
    }
  }
  r.contamination = static_cast<double>(dirty) / r.path_cells;
  return r;
}

TEST(StaticMapBuilder, CrossingVehicleLeavesNoOccupiedVoxelOnItsPath) {
  const StaticMapParams p = defaults();
  const CrossingResult clean = crossVehicle(p, 0.0, 3);
  const CrossingResult noisy = crossVehicle(p, 0.10, 4);
  StaticMapParams no_gate = p;
  no_gate.update.min_static_observations = 1;
  const CrossingResult ungated = crossVehicle(no_gate, 0.10, 4);
  std::printf(
      "[ numbers  ] crossing vehicle: %d path cells; contamination %.4f (dynamic only), "
      "%.4f (10 %% false static per grid), %.4f (same, without the 3-observation gate)\n",
      clean.path_cells, clean.contamination, noisy.contamination, ungated.contamination);
  EXPECT_EQ(clean.contamination, 0.0);
  EXPECT_LE(noisy.contamination, 0.01);
}

TEST(StaticMapBuilder, DynamicAndUnknownCellsNeverTouchTheMap) {
  StaticMapBuilder b(defaults());
  IntegrateStats s;
  for (int k = 0; k < 40; ++k) {
    GridSnapshot g = rdogm::test::makeEgoGrid(50, kRes, 0.0, 0.0, k * kDtUs);
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        // dynamic, unknown, and static/free below their confidence thresholds
        const int m = (row + col) % 4;
        const CellState st = m == 0   ? CellState::kDynamic
                             : m == 1 ? CellState::kUnknown
                             : m == 2 ? CellState::kStatic
                                      : CellState::kFree;
        rdogm::test::setCell(g, col, row, st, m < 2 ? 0.9f : 0.6f);
      }
    }
    ASSERT_EQ(b.integrate(g, s), "");
  }
  EXPECT_EQ(b.nodes(), 0u);
  EXPECT_EQ(b.version(), 0u);
  EXPECT_EQ(s.voxels_updated, 0u);
}

// --- scenario: a static box that later disappears ----------------------------------------------
TEST(StaticMapBuilder, StaticBoxThatDisappearsIsCleared) {
  const StaticMapParams p = defaults();
  StaticMapBuilder b(p);
  IntegrateStats s;
  const auto inBox = [](double x, double y) { return x >= 10 && x < 14.4 && y >= -1 && y < 1; };
  const auto boxOccupiedFraction = [&] {
    int occ = 0, all = 0;
    for (double x = 10.1; x < 14.4; x += kRes) {
      for (double y = -0.9; y < 1.0; y += kRes) {
        ++all;
        occ += rdogm::test::columnAnyOccupied(b.tree(), x, y, p.map.z_min_m, p.map.z_max_m);
      }
    }
    return static_cast<double>(occ) / all;
  };
  std::int64_t t = 0;
  auto scene = [&](bool box_present) {
    GridSnapshot g = rdogm::test::makeEgoGrid(kCells, kRes, 0.0, 0.0, t);
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        const double x = rdogm::test::cellCentreX(g, col), y = rdogm::test::cellCentreY(g, row);
        if (std::hypot(x, y) > kRange_m) continue;
        rdogm::test::setCell(g, col, row,
                             box_present && inBox(x, y) ? CellState::kStatic : CellState::kFree,
                             kConfident);
      }
    }
    t += kDtUs;
    return g;
  };
  for (int k = 0; k < 40; ++k) ASSERT_EQ(b.integrate(scene(true), s), "");  // 2 s parked
  EXPECT_EQ(boxOccupiedFraction(), 1.0);
  const std::int64_t gone_us = t;
  std::int64_t cleared_us = -1;
  for (int k = 0; k < 40; ++k) {  // 2 s after it drove away
    ASSERT_EQ(b.integrate(scene(false), s), "");
    if (cleared_us < 0 && boxOccupiedFraction() == 0.0) cleared_us = t - gone_us;
  }
  std::printf("[ numbers  ] box of %zu columns cleared %.2f s after it left\n",
              static_cast<std::size_t>(22 * 10), cleared_us * 1e-6);
  EXPECT_EQ(boxOccupiedFraction(), 0.0);
  EXPECT_GT(cleared_us, 0);
}

// --- cost ---------------------------------------------------------------------------------------
TEST(StaticMapBuilder, InsertionCostGrowsWithChangedCellsNotWithMapSize) {
  const StaticMapParams p = defaults();
  // A scene that does not change: after saturation no column is written any more.
  auto steady = [&](std::int64_t t) {
    GridSnapshot g = rdogm::test::makeEgoGrid(kCells, kRes, 0.0, 0.0, t);
    for (int row = 0; row < g.height; ++row) {
      for (int col = 0; col < g.width; ++col) {
        const bool wall = col % 10 == 0;  // 20 walls of 200 cells
        rdogm::test::setCell(g, col, row, wall ? CellState::kStatic : CellState::kFree, kConfident);
      }
    }
    return g;
  };
  StaticMapBuilder small(p);
  StaticMapBuilder big(p);
  // The big map already holds a large structure elsewhere (a town block far from this window).
  {
    IntegrateStats s;
    for (int k = 0; k < 8; ++k) {
      GridSnapshot g = rdogm::test::makeGrid(400, 400, kRes, 1000.0, 1000.0, k * 200000);
      for (std::size_t i = 0; i < g.p_static.size(); i += 2) {
        g.p_static[i] = 0.9f;
        g.p_unknown[i] = 0.1f;
      }
      ASSERT_EQ(big.integrate(g, s), "");
    }
  }
  const std::size_t big_nodes_before = big.nodes();
  std::vector<std::uint64_t> written_small, written_big;
  double t_small = 0, t_big = 0;
  for (int k = 0; k < 60; ++k) {
    const GridSnapshot g = steady(10'000'000 + k * kDtUs);
    IntegrateStats s1, s2;
    auto t0 = std::chrono::steady_clock::now();
    ASSERT_EQ(small.integrate(g, s1), "");
    auto t1 = std::chrono::steady_clock::now();
    ASSERT_EQ(big.integrate(g, s2), "");
    auto t2 = std::chrono::steady_clock::now();
    written_small.push_back(s1.voxels_updated);
    written_big.push_back(s2.voxels_updated);
    if (k >= 40) {
      t_small += std::chrono::duration<double>(t1 - t0).count();
      t_big += std::chrono::duration<double>(t2 - t1).count();
    }
  }
  std::uint64_t first_writes = 0;
  for (int k = 0; k < 40; ++k) first_writes += written_small[k];
  std::printf(
      "[ numbers  ] steady 200x200 grid: %llu voxel writes in the first 2 s, %llu in the "
      "last 1 s; %.2f ms per grid on an empty map, %.2f ms on a map of %zu nodes\n",
      static_cast<unsigned long long>(first_writes),
      static_cast<unsigned long long>(written_small.back()), t_small / 20 * 1e3, t_big / 20 * 1e3,
      big_nodes_before);
  EXPECT_EQ(written_small, written_big);  // the same work, whatever the map holds elsewhere
  for (int k = 40; k < 60; ++k) EXPECT_EQ(written_small[k], 0u) << "grid " << k;
  EXPECT_GT(first_writes, 0u);
  EXPECT_GT(big_nodes_before, 10 * small.nodes());
}

// --- file and message ---------------------------------------------------------------------------
TEST(StaticMapBuilder, WrittenFileReadsBackToTheSameTree) {
  const StaticMapParams p = defaults();
  StaticMapBuilder b(p);
  std::mt19937 rng(5);
  IntegrateStats s;
  driveAlongWall(b, WallScene{}, rng, s);
  const std::string path = tmpPath("roundtrip.bt");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(b.saveFile(path), "");
  const double save_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  octomap::OcTree read(0.1);
  ASSERT_TRUE(read.readBinary(path));
  EXPECT_EQ(rdogm::test::sameTree(b.tree(), read), "");
  EXPECT_EQ(read.getResolution(), kRes);
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  std::printf("[ numbers  ] wall map: %zu nodes, file %lld bytes, saved in %.2f ms\n", b.nodes(),
              static_cast<long long>(f.tellg()), save_s * 1e3);
  EXPECT_NE(::access((path + ".tmp").c_str(), F_OK), 0) << "temporary file left behind";

  // The message payload (writeBinaryData, no header) decodes to the same tree.
  const std::vector<std::int8_t> data = b.binaryData();
  std::istringstream in(std::string(reinterpret_cast<const char*>(data.data()), data.size()));
  octomap::OcTree decoded(b.resolution());
  decoded.readBinaryData(in);
  EXPECT_EQ(rdogm::test::sameTree(b.tree(), decoded), "");

  // Loaded and continued: the wall is still there, and more grids keep it.
  StaticMapBuilder again(p);
  ASSERT_EQ(again.loadFile(path), "");
  EXPECT_EQ(rdogm::test::sameTree(b.tree(), again.tree()), "");
  EXPECT_GE(wallRecall(again.tree(), WallScene{}, p), 0.95);
  driveAlongWall(again, WallScene{}, rng, s);
  EXPECT_GE(wallRecall(again.tree(), WallScene{}, p), 0.95);
  std::remove(path.c_str());
}

TEST(StaticMapBuilder, LoadRefusesAMissingOrForeignFile) {
  StaticMapBuilder b(defaults());
  EXPECT_NE(b.loadFile("/nonexistent/map.bt"), "");
  const std::string path = tmpPath("foreign.bt");
  std::ofstream(path) << "not an octomap\n";
  EXPECT_NE(b.loadFile(path), "");
  std::remove(path.c_str());
}

TEST(StaticMapBuilder, InconsistentGridIsRefusedAndChangesNothing) {
  StaticMapBuilder b(defaults());
  IntegrateStats s;
  GridSnapshot g = rdogm::test::makeGrid(10, 10, kRes, 0, 0, 0);
  g.p_static.resize(5);
  EXPECT_NE(b.integrate(g, s), "");
  g = rdogm::test::makeGrid(10, 10, kRes, std::nan(""), 0, 0);
  EXPECT_NE(b.integrate(g, s), "");
  EXPECT_EQ(b.version(), 0u);
}

// --- config -------------------------------------------------------------------------------------
TEST(StaticMapParams, RepositoryConfigLoadsAndBadValuesAreRefusedNamingTheKey) {
  const StaticMapParams p = defaults();
  EXPECT_DOUBLE_EQ(p.map.z_min_m, 0.0);
  EXPECT_DOUBLE_EQ(p.map.z_max_m, 2.0);
  auto refused = [](const std::string& yaml) -> std::string {
    try {
      StaticMapParams::fromYaml(YAML::Load(yaml));
    } catch (const rdogm::static_map::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(refused("sensor_model: {prob_hit: 0.3}").find("sensor_model.prob_hit"),
            std::string::npos);
  EXPECT_NE(refused("map: {z_min_m: 2.0, z_max_m: 1.0}").find("map.z_max_m"), std::string::npos);
  EXPECT_NE(refused("classify: {static_min_prob: abc}").find("classify.static_min_prob"),
            std::string::npos);
  EXPECT_NE(refused("update: {colour: 3}").find("update.colour"), std::string::npos);
  EXPECT_NE(refused("node: {queue_depth: 0}").find("node.queue_depth"), std::string::npos);
  EXPECT_NE(refused("map: {resolution_m: .nan}").find("map.resolution_m"), std::string::npos);
  EXPECT_EQ(refused("map: {resolution_m: 0.1}"), "");
}

}  // namespace
