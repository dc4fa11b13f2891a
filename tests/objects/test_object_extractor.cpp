// ObjectExtractor on hand-made particle blobs: centres, velocities, ids over time, class rule,
// score range, config refusal.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "rdogm/dogm/object_classifier.hpp"
#include "rdogm/dogm/object_extractor.hpp"

namespace rdogm::dogm {
namespace {

constexpr double kRes = 0.2;
constexpr int kCells = 200;  // 40 m x 40 m

struct Blob {
  double cx, cy, length, width, vx, vy;
};

// A grid with the blobs' cells dynamic (P(dyn) = 0.9) and `per_cell` particles in each, velocity
// (vx, vy) + N(0, v_sigma = 0.2) per axis, weights summing to the cell's P(dyn).
class Scene {
 public:
  Scene() {
    geom.width = kCells;
    geom.height = kCells;
    geom.resolution_m = kRes;
    geom.origin_x_m = -20.0;
    geom.origin_y_m = -20.0;
    cells.resize(kCells, kCells);
  }
  void build(const std::vector<Blob>& blobs, std::int64_t t_us, std::int64_t birth_us,
             unsigned seed = 7, int per_cell = 8, double v_sigma = 0.2) {
    cells.fillUnknown();
    particles.resetIndex(kCells * kCells);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> nv(0.0, v_sigma);
    for (const Blob& b : blobs) {
      const int c0 = geom.colOf(b.cx - b.length / 2), c1 = geom.colOf(b.cx + b.length / 2 - 1e-9);
      const int r0 = geom.rowOf(b.cy - b.width / 2), r1 = geom.rowOf(b.cy + b.width / 2 - 1e-9);
      for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) {
          const int i = r * kCells + c;
          cells.p_unknown[i] = 0.05f;
          cells.p_free[i] = 0.0f;
          cells.p_static[i] = 0.05f;
          cells.p_dynamic[i] = 0.9f;
          for (int k = 0; k < per_cell; ++k) {
            const double x = geom.origin_x_m + (c + u(rng)) * kRes;
            const double y = geom.origin_y_m + (r + u(rng)) * kRes;
            particles.push(x, y, static_cast<float>(b.vx + nv(rng)),
                           static_cast<float>(b.vy + nv(rng)), 0.9f / per_cell, birth_us, i);
          }
        }
      }
    }
    particles.sortByCell();
    (void)t_us;
  }
  GridGeometry geom;
  CellGrid cells;
  ParticleSet particles;
};

ObjectParams shippedParams() {
  return ObjectParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/objects.yaml");
}

// The shipped config without the motion and vacated proofs (single-frame extraction is reported
// at once).
ObjectParams testParams() {
  ObjectParams p = shippedParams();
  p.tracking.motion_window_s = 0.0;
  p.tracking.vacate_window_s = 0.0;
  p.score.age_share = 0.5;  // so that the age term is visible in the score test
  return p;
}

const ObjectState* nearest(const std::vector<ObjectState>& objs, double x, double y) {
  const ObjectState* best = nullptr;
  double bd = 1e300;
  for (const auto& o : objs) {
    const double d = std::hypot(o.x_m - x, o.y_m - y);
    if (d < bd) {
      bd = d;
      best = &o;
    }
  }
  return best;
}

TEST(ObjectExtractor, TwoBlobsGiveTwoObjectsWithTheirCentresAndVelocities) {
  Scene s;
  const Blob car{3.0, 3.0, 4.0, 1.6, 8.0, 0.0};
  const Blob ped{-6.0, -4.0, 0.6, 0.6, 0.0, -1.4};
  s.build({car, ped}, 1'000'000, 0);
  ObjectExtractor ex(testParams());
  const auto& objs = ex.extract(s.geom, s.cells, s.particles, 1'000'000);
  ASSERT_EQ(objs.size(), 2u);
  for (const Blob& b : {car, ped}) {
    const ObjectState* o = nearest(objs, b.cx, b.cy);
    ASSERT_NE(o, nullptr);
    EXPECT_NEAR(o->x_m, b.cx, 0.1);  // centre within half a cell
    EXPECT_NEAR(o->y_m, b.cy, 0.1);
    EXPECT_NEAR(o->vx_mps, b.vx, 0.1);  // weighted mean of N(v, 0.2) particles
    EXPECT_NEAR(o->vy_mps, b.vy, 0.1);
    EXPECT_NEAR(o->length_m, std::max(b.length, b.width), kRes + 1e-9);  // box of its cells
    EXPECT_NEAR(o->width_m, std::min(b.length, b.width), kRes + 1e-9);
    EXPECT_GE(o->score, 0.0);
    EXPECT_LE(o->score, 1.0);
    EXPECT_GT(o->num_particles, 0u);
  }
  const ObjectState* c = nearest(objs, car.cx, car.cy);
  EXPECT_NEAR(std::cos(c->yaw_rad), 1.0, 1e-6);  // length axis along x, turned with the motion
  EXPECT_EQ(c->cls, ObjectClass::kCar);
  EXPECT_EQ(nearest(objs, ped.cx, ped.cy)->cls, ObjectClass::kPedestrian);
  EXPECT_NE(objs[0].id, objs[1].id);
}

// The grid follows the ego anywhere the filter accepts it (|x|, |y| <= grid.max_ego_coordinate_m,
// 1e8 m): there the cell means of the particles, the cluster moments and the boxes stay finite and
// exact (tests/reliability CoreBadInput.EgoFarBeyondAnyEarthFrameIsSkippedAndTheFilterGoesOn).
TEST(ObjectExtractor, ObjectsAtTheLargestAcceptedWorldCoordinatesAreFiniteAndInPlace) {
  for (const double origin : {-1.0e8 - 20.0, 1.0e8 - 20.0}) {
    Scene s;
    s.geom.origin_x_m = origin;
    s.geom.origin_y_m = -origin - 40.0;
    const Blob car{origin + 23.0, -origin - 37.0, 4.0, 1.6, 8.0, 0.0};
    s.build({car}, 1'000'000, 0);
    ObjectExtractor ex(testParams());
    const auto& objs = ex.extract(s.geom, s.cells, s.particles, 1'000'000);
    ASSERT_EQ(objs.size(), 1u) << origin;
    EXPECT_NEAR(objs[0].x_m, car.cx, 0.1);
    EXPECT_NEAR(objs[0].y_m, car.cy, 0.1);
    EXPECT_NEAR(objs[0].vx_mps, car.vx, 0.1);
    EXPECT_NEAR(objs[0].length_m, car.length, kRes + 1e-9);
    EXPECT_NEAR(objs[0].width_m, car.width, kRes + 1e-9);
  }
}

TEST(ObjectExtractor, ClusteringCellsFindsTheObjectsOfClusteringParticles) {
  // Cells weighed by their particles (cluster.unit cells) against every particle: the same
  // objects, each with the same particles, so the same centre, velocity and box.
  Scene s;
  const Blob car{3.0, 3.0, 4.0, 1.6, 8.0, 0.0};
  const Blob ped{-6.0, -4.0, 0.6, 0.6, 0.0, -1.4};
  const Blob bike{8.0, -9.0, 1.8, 0.6, -3.0, 3.0};
  const Blob van{-8.0, 9.0, 5.0, 2.0, 0.0, 6.0};
  s.build({car, ped, bike, van}, 1'000'000, 0, 11, 6);
  ObjectParams pc = testParams(), pp = testParams();
  pc.cluster.unit = ClusterUnit::kCells;
  pp.cluster.unit = ClusterUnit::kParticles;
  ObjectExtractor by_cell(pc), by_particle(pp);
  const auto cells = by_cell.extract(s.geom, s.cells, s.particles, 1'000'000);
  const auto particles = by_particle.extract(s.geom, s.cells, s.particles, 1'000'000);
  ASSERT_EQ(cells.size(), 4u);
  ASSERT_EQ(particles.size(), 4u);
  EXPECT_EQ(by_cell.lastStats().clustered_particles, by_particle.lastStats().clustered_particles);
  for (const Blob& b : {car, ped, bike, van}) {
    const ObjectState* c = nearest(cells, b.cx, b.cy);
    const ObjectState* p = nearest(particles, b.cx, b.cy);
    ASSERT_NE(c, nullptr);
    EXPECT_NEAR(c->x_m, b.cx, 0.1);
    EXPECT_NEAR(c->y_m, b.cy, 0.1);
    EXPECT_EQ(c->num_particles, p->num_particles);
    EXPECT_NEAR(c->x_m, p->x_m, 1e-9);
    EXPECT_NEAR(c->y_m, p->y_m, 1e-9);
    EXPECT_NEAR(c->vx_mps, p->vx_mps, 1e-9);
    EXPECT_NEAR(c->vy_mps, p->vy_mps, 1e-9);
    EXPECT_NEAR(c->length_m, p->length_m, 1e-9);
    EXPECT_EQ(c->cls, p->cls);
  }
}

TEST(ObjectExtractor, IdsAreStableOverTenFramesAndAgeIncreases) {
  Scene s;
  ObjectExtractor ex(testParams());
  constexpr std::int64_t kDtUs = 50'000;  // 20 Hz
  constexpr double kVx = 6.0, kVy = 2.0;
  std::uint32_t id = 0;
  double last_age = -1.0;
  for (int k = 0; k < 10; ++k) {
    const std::int64_t t = 1'000'000 + k * kDtUs;
    const double dt_s = k * kDtUs * 1e-6;
    s.build({{-5.0 + kVx * dt_s, -2.0 + kVy * dt_s, 3.0, 1.4, kVx, kVy}}, t, 1'000'000, 100 + k);
    const auto& objs = ex.extract(s.geom, s.cells, s.particles, t);
    ASSERT_EQ(objs.size(), 1u) << "frame " << k;
    if (k == 0) id = objs[0].id;
    EXPECT_EQ(objs[0].id, id) << "frame " << k;
    EXPECT_NEAR(objs[0].age_s, dt_s, 1e-9);
    EXPECT_GT(objs[0].age_s, last_age);
    last_age = objs[0].age_s;
  }
  // Gone for longer than max_coast_s, then back: a new id.
  const std::int64_t t_back = 1'000'000 + 9 * kDtUs + 2'000'000;
  s.build({{10.0, 5.0, 3.0, 1.4, kVx, kVy}}, t_back, t_back);
  const auto& objs = ex.extract(s.geom, s.cells, s.particles, t_back);
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_NE(objs[0].id, id);
  EXPECT_EQ(objs[0].age_s, 0.0);
}

TEST(ObjectExtractor, OlderParticlesGiveAHigherScoreInUnitRange) {
  Scene s;
  ObjectExtractor ex(testParams());
  s.build({{0.0, 0.0, 2.0, 1.0, 3.0, 0.0}}, 1'000'000, 1'000'000);  // age 0
  const double young = ex.extract(s.geom, s.cells, s.particles, 1'000'000).at(0).score;
  ex.reset();
  s.build({{0.0, 0.0, 2.0, 1.0, 3.0, 0.0}}, 3'000'000, 1'000'000);  // age 2 s
  const double old = ex.extract(s.geom, s.cells, s.particles, 3'000'000).at(0).score;
  EXPECT_GE(young, 0.0);
  EXPECT_LE(old, 1.0);
  EXPECT_GT(old, young + 0.2);
}

TEST(ObjectExtractor, SlowAndStaticBlobsGiveNoObject) {
  Scene s;
  ObjectParams p = testParams();
  ObjectExtractor ex(p);
  s.build({{0.0, 0.0, 2.0, 1.0, 0.05, 0.0}}, 1'000'000, 0);
  EXPECT_TRUE(ex.extract(s.geom, s.cells, s.particles, 1'000'000).empty());
  EXPECT_EQ(ex.lastStats().dropped_slow, 1u);
  // Cells whose most probable state is static are not clustered at all.
  s.build({{0.0, 0.0, 2.0, 1.0, 5.0, 0.0}}, 2'000'000, 0);
  for (std::size_t i = 0; i < s.cells.p_dynamic.size(); ++i) {
    if (s.cells.p_dynamic[i] > 0.5f) {
      s.cells.p_dynamic[i] = 0.3f;
      s.cells.p_static[i] = 0.65f;
    }
  }
  EXPECT_TRUE(ex.extract(s.geom, s.cells, s.particles, 2'000'000).empty());
  EXPECT_EQ(ex.lastStats().clustered_particles, 0u);
}

TEST(ObjectExtractor, ClusterWhoseVelocitySpreadDwarfsItsSpeedIsDropped) {
  // filter.max_velocity_spread_ratio: particles with random velocities left around a track (their
  // spread 4 m/s per axis, mean 1 m/s) are no object; a pedestrian's coherent particles (spread
  // 0.2 m/s) are. Particles 1 s old: tested, so the test applies.
  const ObjectParams p = testParams();
  ASSERT_DOUBLE_EQ(p.filter.max_velocity_spread_ratio, 1.0);
  for (const double ratio : {1.0, 0.0}) {
    ObjectParams q = p;
    q.filter.max_velocity_spread_ratio = ratio;
    ObjectExtractor ex(q);
    Scene smear, ped;
    smear.build({{5.0, 5.0, 2.0, 1.0, 1.0, 0.0}}, 1'000'000, 0, 11, 8, 4.0);
    ped.build({{5.0, 5.0, 2.0, 1.0, 1.0, 0.0}}, 1'000'000, 0, 11, 8, 0.2);
    const auto& smear_objs = ex.extract(smear.geom, smear.cells, smear.particles, 1'000'000);
    EXPECT_EQ(smear_objs.size(), ratio > 0.0 ? 0u : 1u) << "ratio " << ratio;
    EXPECT_EQ(ex.lastStats().dropped_incoherent, ratio > 0.0 ? 1u : 0u);
    EXPECT_EQ(ex.extract(ped.geom, ped.cells, ped.particles, 2'000'000).size(), 1u);
  }
  // The same smear born in this scan: no particle has been tested yet, the spread is the birth
  // prior's, and the cluster is not judged by it (it becomes an object; the motion proof and
  // the other filters remain).
  ObjectExtractor ex(p);
  Scene young;
  young.build({{5.0, 5.0, 2.0, 1.0, 1.0, 0.0}}, 1'000'000, 1'000'000, 11, 8, 4.0);
  EXPECT_EQ(ex.extract(young.geom, young.cells, young.particles, 1'000'000).size(), 1u);
  EXPECT_EQ(ex.lastStats().dropped_incoherent, 0u);
}

TEST(ObjectExtractor, VelocityComesFromParticlesOldEnoughToHaveBeenTested) {
  // velocity.min_particle_age_s: newborn particles carry a tangential velocity drawn from the
  // birth prior; the object's velocity is the mean of the particles that survived some cycles.
  // A car at (8, 0) m/s, 1 s old particles; as many newborn ones at (8, 10) m/s in its cells.
  const std::int64_t t = 1'000'000;
  for (const double min_age : {0.5, 0.0}) {
    ObjectParams p = testParams();
    p.velocity.min_particle_age_s = min_age;
    Scene s;
    s.build({{3.0, 3.0, 4.0, 1.6, 8.0, 0.0}}, t, 0);
    const std::size_t n_old = s.particles.size();
    for (std::size_t k = 0; k < n_old; ++k) {
      s.particles.push(s.particles.x_m[k], s.particles.y_m[k], 8.0f, 10.0f, s.particles.weight[k],
                       t, s.particles.cell[k]);
    }
    s.particles.sortByCell();
    ObjectExtractor ex(p);
    const auto& objs = ex.extract(s.geom, s.cells, s.particles, t);
    ASSERT_EQ(objs.size(), 1u) << "min age " << min_age;
    EXPECT_NEAR(objs[0].vx_mps, 8.0, 0.1);
    // Old particles only: 0 (their N(0, 0.2) noise); all: the mean of 0 and 10 with equal weights.
    EXPECT_NEAR(objs[0].vy_mps, min_age > 0.0 ? 0.0 : 5.0, 0.1) << "min age " << min_age;
  }
  // Only newborn particles: the velocity falls back to all of them (the object is not lost).
  ObjectParams p = testParams();
  ASSERT_DOUBLE_EQ(p.velocity.min_particle_age_s, 0.5);
  Scene young;
  young.build({{3.0, 3.0, 4.0, 1.6, 8.0, 0.0}}, t, t);
  ObjectExtractor ex(p);
  const auto& objs = ex.extract(young.geom, young.cells, young.particles, t);
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_NEAR(objs[0].vx_mps, 8.0, 0.1);
  EXPECT_NEAR(objs[0].vy_mps, 0.0, 0.1);
}

TEST(ObjectExtractor, MotionProofReportsMovingBlobsAndHoldsBackOnesThatStayPut) {
  Scene s;
  const ObjectParams p = shippedParams();
  ASSERT_GT(p.tracking.motion_window_s, 0.0);
  ObjectExtractor ex(p);
  constexpr std::int64_t kDtUs = 50'000;
  const int frames = static_cast<int>(std::ceil(p.tracking.motion_window_s / 0.05)) + 3;
  // Blob A moves with its particles (6 m/s); blob B claims 6 m/s but stays where it is (a false
  // dynamic patch on static structure).
  std::size_t reported_a = 0, reported_b = 0, unproven = 0;
  for (int k = 0; k < frames; ++k) {
    const std::int64_t t = 1'000'000 + k * kDtUs;
    const double dt_s = k * kDtUs * 1e-6;
    s.build({{-10.0 + 6.0 * dt_s, 0.0, 3.0, 1.4, 6.0, 0.0}, {5.0, 8.0, 3.0, 1.4, 6.0, 0.0}}, t,
            1'000'000, 300 + k);
    const auto& objs = ex.extract(s.geom, s.cells, s.particles, t);
    unproven += ex.lastStats().unproven;
    for (const auto& o : objs) (o.y_m < 4.0 ? reported_a : reported_b)++;
  }
  const int young = static_cast<int>(std::ceil(p.tracking.motion_window_s / 0.05));
  EXPECT_EQ(reported_b, 0u);
  EXPECT_GE(reported_a, static_cast<std::size_t>(frames - young - 1));
  EXPECT_GT(unproven, 0u);
}

// tracking.doppler_proof_s: a young track is reported before the motion window once its cluster
// held, for that much frame time (each frame counts the time since the previous one, the first
// after a reset nothing), a cell measured occupied in the last doppler_window_s by a detection
// with |range rate| >= doppler_min_speed_mps. A patch on static structure (|v_r| 0.2) and a cell
// measured 0.3 s ago prove nothing. Frames twice as often take as long, twice as many frames.
TEST(ObjectExtractor, DopplerProofReportsYoungTracksWithMovingDetections) {
  ObjectParams p = shippedParams();
  EXPECT_DOUBLE_EQ(p.tracking.doppler_proof_s, 0.12);  // 12 frames at 98 Hz
  p.tracking.motion_window_s = 0.5;  // 10 frames of 50 ms before the window proves anything
  p.tracking.doppler_proof_s = 0.09;  // two frame intervals of 50 ms
  p.tracking.doppler_min_speed_mps = 1.0;
  p.tracking.doppler_window_s = 0.1;
  p.cells.max_since_occupied_s = 0.0;  // every dynamic cell counts (not under test here)
  const auto run = [&](const ObjectParams& params, float vr, std::int64_t age_us,
                       std::int64_t dt_us = 50'000) {
    Scene s;
    s.cells.enableOccupiedHold();
    ObjectExtractor ex(params);
    std::vector<std::size_t> reported;  // objects per frame
    for (int k = 0; k < 6; ++k) {
      const std::int64_t t = 1'000'000 + k * dt_us;
      const Blob b{-10.0 + 6.0 * k * dt_us * 1e-6, 0.0, 3.0, 1.4, 6.0, 0.0};
      s.build({b}, t, 1'000'000, 500 + k);
      const int c = s.geom.cellIndex(b.cx, b.cy);
      s.cells.last_occupied_us[static_cast<std::size_t>(c)] = t - age_us;
      s.cells.last_occupied_vr[static_cast<std::size_t>(c)] = vr;
      reported.push_back(ex.extract(s.geom, s.cells, s.particles, t).size());
    }
    return reported;
  };
  // Proven in the third frame (k = 2, 0.1 s), long before the 0.5 s window; at 25 ms in the fifth.
  EXPECT_EQ(run(p, 6.0f, 0), (std::vector<std::size_t>{0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(run(p, 6.0f, 0, 25'000), (std::vector<std::size_t>{0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(run(p, 0.2f, 0), (std::vector<std::size_t>(6, 0)));        // static structure
  EXPECT_EQ(run(p, 6.0f, 300'000), (std::vector<std::size_t>(6, 0)));  // not recent
  ObjectParams off = p;
  off.tracking.doppler_proof_s = 0.0;
  EXPECT_EQ(run(off, 6.0f, 0), (std::vector<std::size_t>(6, 0)));
}

// tracking.vacate_*: a track without the radar's evidence of motion (no cell of its cluster hit
// by a detection with |range rate| >= vacate_doppler_min_speed_mps for doppler_proof_s) is
// reported only once the place where its centre was vacate_window_s ago is no longer measured
// occupied; once proven it stays proven. A blob at 2 m/s, frames of 50 ms, 0.5 s window: reported
// from the tenth frame on; never while its old place stays occupied (static structure under a
// drifting patch); from the motion proof on with a range rate of 0.7 m/s (exempt) or the rule off.
TEST(ObjectExtractor, VacatedProofHoldsBackTracksWithoutDopplerUntilTheirOldPlaceIsFree) {
  ObjectParams p = shippedParams();
  p.tracking.motion_window_s = 0.2;   // proven motion from the fourth frame
  p.tracking.doppler_proof_s = 0.09;  // two frame intervals
  p.tracking.doppler_min_speed_mps = 1.0;
  p.tracking.doppler_window_s = 0.1;
  p.tracking.vacate_window_s = 0.5;
  p.tracking.vacate_radius_m = 0.4;
  p.tracking.vacate_since_s = 0.3;
  p.tracking.vacate_doppler_min_speed_mps = 0.5;
  p.cells.max_since_occupied_s = 0.0;  // every dynamic cell counts (not under test here)
  constexpr std::int64_t kDtUs = 50'000;
  constexpr int kFrames = 16;
  // `stamp_from`: the frame from which the place of the centre 0.5 s earlier is measured occupied.
  const auto run = [&](const ObjectParams& params, float vr, int stamp_from) {
    Scene s;
    s.cells.enableOccupiedHold();
    ObjectExtractor ex(params);
    std::vector<std::size_t> reported;
    std::size_t not_vacated = 0;
    for (int k = 0; k < kFrames; ++k) {
      const std::int64_t t = 1'000'000 + k * kDtUs;
      const double x = -10.0 + 2.0 * k * kDtUs * 1e-6;
      s.build({Blob{x, 0.0, 1.0, 0.6, 2.0, 0.0}}, t, 1'000'000, 700 + k);
      const auto c = static_cast<std::size_t>(s.geom.cellIndex(x, 0.0));
      s.cells.last_occupied_us[c] = t;
      s.cells.last_occupied_vr[c] = vr;
      if (k >= stamp_from) {
        const auto old = static_cast<std::size_t>(s.geom.cellIndex(x - 1.0, 0.0));
        s.cells.last_occupied_us[old] = t;
      }
      reported.push_back(ex.extract(s.geom, s.cells, s.particles, t).size());
      not_vacated += ex.lastStats().not_vacated;
    }
    return std::make_pair(reported, not_vacated);
  };
  const auto from = [](int k0) {
    std::vector<std::size_t> v(kFrames, 0);
    for (int k = k0; k < kFrames; ++k) v[static_cast<std::size_t>(k)] = 1;
    return v;
  };
  const auto vacated = run(p, 0.0f, kFrames);
  EXPECT_EQ(vacated.first, from(10));
  EXPECT_EQ(vacated.second, 6u);  // frames 4-9: motion proven, the window not yet over
  EXPECT_EQ(run(p, 0.0f, 0).first, from(kFrames));  // its old place stays occupied
  EXPECT_EQ(run(p, 0.0f, 11).first, from(10));      // proven once, stays proven
  EXPECT_EQ(run(p, 0.7f, 0).first, from(4));        // the radar saw it move: exempt
  ObjectParams strict = p;
  strict.tracking.vacate_doppler_min_speed_mps = 1.0;
  EXPECT_EQ(run(strict, 0.7f, 0).first, from(kFrames));
  ObjectParams off = p;
  off.tracking.vacate_window_s = 0.0;
  EXPECT_EQ(run(off, 0.0f, 0).first, from(4));
}

// tracking.extent_tau_s: the class rule's length is an EMA with a time constant, not a per-frame
// factor. A slow 2 m cluster (pedestrian) grows to 6 m: it is a pedestrian group once the EMA
// reaches 3 m, tau ln(4/3) = 13 ms after the jump at 10 ms frames as at 2 ms frames.
TEST(ObjectExtractor, ExtentSmoothingHasATimeConstantNotAFrameFactor) {
  ObjectParams p = testParams();
  p.tracking.keep_max_extent = false;  // the EMA alone decides
  const double tau = p.tracking.extent_tau_s;
  EXPECT_DOUBLE_EQ(tau, 0.046);
  const double t_switch = tau * std::log(4.0 / 3.0);
  for (const std::int64_t dt_us : {10'000, 2'000}) {
    Scene s;
    ObjectExtractor ex(p);
    double switched_s = -1.0;
    for (int k = 0; k < 25 && switched_s < 0.0; ++k) {
      const std::int64_t t = 1'000'000 + k * dt_us;
      const double len = k < 5 ? 2.0 : 6.0;
      s.build({Blob{0.0, 0.0, len, 0.6, 2.0, 0.0}}, t, 1'000'000, 900 + k);
      const auto& objs = ex.extract(s.geom, s.cells, s.particles, t);
      ASSERT_EQ(objs.size(), 1u) << k;
      if (k < 5) {
        ASSERT_EQ(objs[0].cls, ObjectClass::kPedestrian) << k;
      } else if (objs[0].cls != ObjectClass::kPedestrian) {
        EXPECT_EQ(objs[0].cls, ObjectClass::kPedestrianGroup);
        switched_s = (k - 4) * dt_us * 1e-6;
      }
    }
    EXPECT_GE(switched_s, t_switch) << dt_us;
    EXPECT_LT(switched_s, t_switch + dt_us * 1e-6) << dt_us;
  }
}

// cells.max_since_occupied_s / occupied_radius_m: dynamic cells that no scan measured occupied
// lately, nor a cell within the radius, are left out (particles carry dynamic mass into unobserved
// space); without the grid's occupied times, or with the rule off, every blob counts.
TEST(ObjectExtractor, OnlyCellsNearARecentOccupiedMeasurementAreClustered) {
  Scene s;
  const Blob fresh{-8.0, 0.0, 3.0, 1.4, 6.0, 0.0};  // its cells measured occupied 0.1 s ago
  const Blob near{0.0, 8.0, 3.0, 1.4, 6.0, 0.0};    // only a cell 0.4 m beyond its end, 0.1 s ago
  const Blob stale{8.0, 0.0, 3.0, 1.4, 6.0, 0.0};   // measured occupied 0.5 s ago
  const Blob far{0.0, -8.0, 3.0, 1.4, 6.0, 0.0};    // a recent cell 1.4 m beyond its end
  const std::int64_t t = 2'000'000;
  s.build({fresh, near, stale, far}, t, 1'000'000);
  ObjectParams p = testParams();
  p.cells.max_since_occupied_s = 0.3;
  p.cells.occupied_radius_m = 1.0;
  {
    ObjectExtractor ex(p);  // a grid without occupied times is not filtered
    EXPECT_EQ(ex.extract(s.geom, s.cells, s.particles, t).size(), 4u);
  }
  s.cells.enableOccupiedHold();
  const auto stamp = [&](const Blob& b, std::int64_t when) {
    for (double x = b.cx - b.length / 2 + 0.1; x < b.cx + b.length / 2; x += kRes) {
      for (double y = b.cy - b.width / 2 + 0.1; y < b.cy + b.width / 2; y += kRes) {
        s.cells.last_occupied_us[static_cast<std::size_t>(s.geom.cellIndex(x, y))] = when;
      }
    }
  };
  stamp(fresh, t - 100'000);
  stamp(stale, t - 500'000);
  s.cells.last_occupied_us[static_cast<std::size_t>(
      s.geom.cellIndex(near.cx + near.length / 2 + 0.4, near.cy))] = t - 100'000;
  s.cells.last_occupied_us[static_cast<std::size_t>(
      s.geom.cellIndex(far.cx + far.length / 2 + 1.4, far.cy))] = t - 100'000;
  {
    ObjectExtractor ex(p);
    const auto& objs = ex.extract(s.geom, s.cells, s.particles, t);
    ASSERT_EQ(objs.size(), 2u);
    const ObjectState* a = nearest(objs, fresh.cx, fresh.cy);
    const ObjectState* b = nearest(objs, near.cx, near.cy);
    EXPECT_LT(std::hypot(a->x_m - fresh.cx, a->y_m - fresh.cy), 0.1);
    // Of `near` only the cells within 1 m (5 cells) of that cell: the columns centred at 1.0, 1.2
    // and 1.4 m (the stamped cell is centred at 1.9 m).
    EXPECT_NEAR(b->x_m, 1.2, 0.1);
    EXPECT_NEAR(b->y_m, near.cy, 0.1);
  }
  {
    p.cells.max_since_occupied_s = 0.0;  // off
    ObjectExtractor ex(p);
    EXPECT_EQ(ex.extract(s.geom, s.cells, s.particles, t).size(), 4u);
  }
}

// tracking.min_scan_periods: the look-back windows are at least that many scan periods of the
// slowest radar (ExtractionInput::scan_period_s), so at 2 Hz the previous scan is inside them; at
// 13 Hz and faster the shipped windows are unchanged.
TEST(ObjectExtractor, LookBackWindowsWidenToTheRadarsScanPeriod) {
  ObjectParams p = testParams();
  p.tracking.min_scan_periods = 1.2;
  p.tracking.max_coast_s = 0.5;
  p.cells.max_since_occupied_s = 0.3;
  const Blob b{-5.0, 0.0, 3.0, 1.4, 6.0, 0.0};
  const std::int64_t t0 = 2'000'000, t1 = t0 + 550'000;  // the next scan 0.55 s later
  // Frame ids over two frames 0.55 s apart; cells measured occupied 0.45 s before each frame.
  const auto run = [&](double period_s, std::size_t& n0, std::size_t& n1) {
    Scene s;
    s.cells.enableOccupiedHold();
    ObjectExtractor ex(p);
    std::uint32_t id0 = 0;
    for (const std::int64_t t : {t0, t1}) {
      const double dx = (t - t0) * 1e-6 * b.vx;
      s.build({{b.cx + dx, b.cy, b.length, b.width, b.vx, b.vy}}, t, t0 - 1'000'000);
      std::fill(s.cells.last_occupied_us.begin(), s.cells.last_occupied_us.end(), t - 450'000);
      const auto& objs = ex.extract(s.geom, s.cells, s.particles, t, period_s);
      (t == t0 ? n0 : n1) = objs.size();
      if (objs.empty()) continue;
      if (t == t0) id0 = objs[0].id;
      if (t == t1) return objs[0].id == id0;
    }
    return false;
  };
  std::size_t n0 = 9, n1 = 9;
  // 2 Hz (0.55 s measured): windows 0.66 s. The cells measured 0.45 s ago count; the track seen
  // 0.55 s ago keeps its id.
  EXPECT_TRUE(run(0.55, n0, n1));
  EXPECT_EQ(n0, 1u);
  EXPECT_EQ(n1, 1u);
  // As written (period unknown, or 13 Hz: 1.2 x 0.077 s is below every window): those cells are
  // stale, no object.
  run(0.0, n0, n1);
  EXPECT_EQ(n0 + n1, 0u);
  run(1.0 / 13.0, n0, n1);
  EXPECT_EQ(n0 + n1, 0u);
  // The coast alone (occupied rule off): 0.55 s > max_coast_s ends the track unless widened.
  p.cells.max_since_occupied_s = 0.0;
  EXPECT_FALSE(run(1.0 / 13.0, n0, n1));
  EXPECT_EQ(n1, 1u);
  EXPECT_TRUE(run(0.55, n0, n1));
  p.tracking.min_scan_periods = 0.0;  // off: the windows as written
  EXPECT_FALSE(run(0.55, n0, n1));
}

// Bit-equality of two doubles (== would also accept -0.0 vs 0.0).
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectIdentical(const std::vector<ObjectState>& a, const std::vector<ObjectState>& b,
                     int frame) {
  ASSERT_EQ(a.size(), b.size()) << "frame " << frame;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id) << "frame " << frame << " object " << i;
    EXPECT_EQ(a[i].cls, b[i].cls) << "frame " << frame << " object " << i;
    EXPECT_EQ(a[i].num_particles, b[i].num_particles) << "frame " << frame << " object " << i;
    for (auto m : {&ObjectState::score, &ObjectState::x_m, &ObjectState::y_m, &ObjectState::vx_mps,
                   &ObjectState::vy_mps, &ObjectState::length_m, &ObjectState::width_m,
                   &ObjectState::yaw_rad, &ObjectState::age_s}) {
      EXPECT_TRUE(sameBits(a[i].*m, b[i].*m)) << "frame " << frame << " object " << i;
    }
  }
}

// The node's split path (gather on the filter thread, finish on a worker; here every frame is
// gathered before any is finished, into two alternating buffers, as a hand-off queue would) gives
// bit-identical objects, details and stats to extract() over a moving scene with a time jump.
TEST(ObjectExtractor, GatherThenFinishIsBitIdenticalToExtract) {
  const ObjectParams p = shippedParams();
  ObjectExtractor whole(p), split(p);
  constexpr std::int64_t kDtUs = 50'000;
  constexpr int kFrames = 30;
  std::vector<std::int64_t> times;
  for (int k = 0; k < kFrames; ++k) {
    times.push_back(1'000'000 + k * kDtUs + (k >= 20 ? 3'000'000 : 0));  // coast gap at 20
  }
  std::vector<std::vector<ObjectState>> expected;
  std::vector<std::vector<ObjectDetail>> expected_details;
  std::vector<ExtractionStats> expected_stats;
  std::vector<ExtractionInput> inputs(kFrames);
  Scene s;
  std::size_t total_objects = 0;
  for (int k = 0; k < kFrames; ++k) {
    const double t_s = (times[k] - 1'000'000) * 1e-6;
    // A car, a pedestrian crossing it, a cyclist, and a static false patch claiming motion.
    s.build({{-12.0 + 8.0 * t_s, 2.0, 4.0, 1.6, 8.0, 0.0},
             {1.0, -6.0 + 1.4 * t_s, 0.6, 0.6, 0.0, 1.4},
             {8.0 - 4.0 * t_s, -8.0 + 1.0 * t_s, 1.8, 0.6, -4.0, 1.0},
             {10.0, 10.0, 2.0, 1.0, 5.0, 0.0}},
            times[k], 1'000'000 + (k / 5) * 5 * kDtUs, 500 + k);
    expected.push_back(whole.extract(s.geom, s.cells, s.particles, times[k]));
    expected_details.push_back(whole.details());
    expected_stats.push_back(whole.lastStats());
    total_objects += expected.back().size();
    split.gather(s.geom, s.cells, s.particles, times[k], inputs[k]);
  }
  std::size_t most = 0;
  for (const auto& e : expected) most = std::max(most, e.size());
  ASSERT_GE(total_objects, static_cast<std::size_t>(kFrames / 2));  // the scene has objects
  ASSERT_GE(most, 2u);
  ExtractionInput buffers[2];
  for (int k = 0; k < kFrames; ++k) {
    buffers[k % 2] = inputs[k];
    const auto& objs = split.finish(buffers[k % 2]);
    expectIdentical(expected[k], objs, k);
    ASSERT_EQ(expected_details[k].size(), split.details().size());
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const ObjectDetail &a = expected_details[k][i], &b = split.details()[i];
      EXPECT_EQ(a.cells, b.cells);
      EXPECT_TRUE(sameBits(a.mass, b.mass) && sameBits(a.mean_age_s, b.mean_age_s) &&
                  sameBits(a.velocity_std_mps, b.velocity_std_mps) &&
                  sameBits(a.mean_p_dynamic, b.mean_p_dynamic))
          << "frame " << k << " object " << i;
    }
    const ExtractionStats &a = expected_stats[k], &b = split.lastStats();
    EXPECT_EQ(a.dynamic_cells, b.dynamic_cells);
    EXPECT_EQ(a.clustered_particles, b.clustered_particles);
    EXPECT_EQ(a.clusters, b.clusters);
    EXPECT_EQ(a.new_tracks, b.new_tracks);
    EXPECT_EQ(a.unproven, b.unproven);
    EXPECT_EQ(a.not_moving, b.not_moving);
    EXPECT_EQ(a.dropped_small + a.dropped_slow + a.dropped_long + a.dropped_incoherent,
              b.dropped_small + b.dropped_slow + b.dropped_long + b.dropped_incoherent);
  }
  // reset() forgets the tracks the same way on both paths.
  whole.reset();
  split.reset();
  const auto& after_reset = whole.extract(s.geom, s.cells, s.particles, times.back() + kDtUs);
  split.gather(s.geom, s.cells, s.particles, times.back() + kDtUs, buffers[0]);
  expectIdentical(after_reset, split.finish(buffers[0]), kFrames);
}

TEST(ObjectClassRule, TypicalExtentsAndSpeeds) {
  const ObjectClassParams c = shippedParams().classes;
  // length, width, speed → class (true extents and the partial extents radar sees).
  EXPECT_EQ(classifyObject(4.5, 1.8, 8.3, c), ObjectClass::kCar);
  EXPECT_EQ(classifyObject(3.2, 1.6, 12.0, c), ObjectClass::kCar);
  EXPECT_EQ(classifyObject(15.0, 2.5, 8.0, c), ObjectClass::kLargeVehicle);  // bus + smear
  EXPECT_EQ(classifyObject(9.0, 2.5, 8.0, c), ObjectClass::kCar);  // a smeared car cluster
  EXPECT_EQ(classifyObject(1.8, 0.6, 5.0, c), ObjectClass::kTwoWheeler);
  // Rule 4's speed band: a cyclist's cluster smeared to car size (urban: 2-5 m long at 3 m/s).
  ASSERT_DOUBLE_EQ(c.two_wheeler_max_speed_mps, 5.0);
  EXPECT_EQ(classifyObject(4.5, 1.8, 3.2, c), ObjectClass::kTwoWheeler);
  EXPECT_EQ(classifyObject(4.5, 1.8, 5.5, c), ObjectClass::kCar);
  ObjectClassParams extent_only = c;
  extent_only.two_wheeler_max_speed_mps = 0.0;
  EXPECT_EQ(classifyObject(4.5, 1.8, 3.2, extent_only), ObjectClass::kCar);
  EXPECT_EQ(classifyObject(2.2, 0.8, 12.0, c), ObjectClass::kTwoWheeler);
  EXPECT_EQ(classifyObject(0.5, 0.5, 1.3, c), ObjectClass::kPedestrian);
  EXPECT_EQ(classifyObject(0.8, 0.4, 1.0, c), ObjectClass::kPedestrian);
  EXPECT_EQ(classifyObject(2.6, 1.4, 1.5, c), ObjectClass::kPedestrian);  // median urban cluster
  EXPECT_EQ(classifyObject(5.2, 2.6, 1.3, c), ObjectClass::kPedestrianGroup);  // median group
  EXPECT_EQ(classifyObject(0.6, 3.2, 1.2, c), ObjectClass::kPedestrianGroup);  // width > length
  // Slow clusters inflated by neighbouring false dynamic cells stay pedestrian-like.
  EXPECT_EQ(classifyObject(7.0, 3.0, 1.4, c), ObjectClass::kPedestrianGroup);
  EXPECT_EQ(classifyObject(1.0, 0.6, 0.6, c), ObjectClass::kPedestrian);
}

TEST(ObjectParams, ShippedConfigLoadsAndBadValuesAreRefusedNamingTheKey) {
  EXPECT_NO_THROW(shippedParams());
  auto refused = [](const std::string& yaml, const std::string& key) {
    try {
      ObjectParams::fromYaml(YAML::Load(yaml));
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("'" + key + "'"), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "not refused: " << yaml;
  };
  refused("cluster: {min_cluster_size: 1}", "cluster.min_cluster_size");
  refused("cells: {max_since_occupied_s: -0.1}", "cells.max_since_occupied_s");
  refused("tracking: {min_scan_periods: -1}", "tracking.min_scan_periods");
  refused("tracking: {doppler_proof_s: -1}", "tracking.doppler_proof_s");
  refused("tracking: {extent_tau_s: -0.1}", "tracking.extent_tau_s");
  refused("cells: {occupied_radius_m: .nan}", "cells.occupied_radius_m");
  refused("cells: {occupied_radius_m: 1e300}", "cells.occupied_radius_m");
  refused("cluster: {selection: best}", "cluster.selection");
  refused("cluster: {unit: voxels}", "cluster.unit");
  refused("score: {age_share: 1.5}", "score.age_share");
  refused("tracking: {gate_m: -1}", "tracking.gate_m");
  refused("tracking: {gate_m: abc}", "tracking.gate_m");
  refused("filter: {min_cels: 3}", "filter.min_cels");
  refused("filter: {max_velocity_spread_ratio: -1}", "filter.max_velocity_spread_ratio");
  refused("velocity: {min_particle_age_s: -0.1}", "velocity.min_particle_age_s");
  refused("velocity: {min_age: 1}", "velocity.min_age");
  refused("classes: {two_wheeler_max_speed_mps: -2}", "classes.two_wheeler_max_speed_mps");
  refused("foo: 1", "foo");
}

}  // namespace
}  // namespace rdogm::dogm
