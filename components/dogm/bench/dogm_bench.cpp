// dogm_bench (issue 9): a full DOGM cycle at the paper's and a large scale, the memory-bandwidth
// floor, one benchmark per step and a grid / detections / particles sweep. The input is a
// synthetic urban-ish scene generated deterministically here (walls, poles, moving targets, five
// radars at staggered times, ego driving and turning); every benchmark is warmed up before timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "rdogm/dogm/dogm_filter.hpp"

namespace rdogm::dogm {
namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr int kPaperTargets = 2;               // steady state about 10k particles
constexpr int kLargeTargets = 10;              // about 100k particles
constexpr std::int64_t kScanPeriodUs = 70000;  // one cycle: each radar once, about 14 Hz

struct Point {
  double x, y, vx, vy, rcs;
};

/// Deterministic scene: static structure along a road and moving targets, all in the world frame.
class Scene {
 public:
  Scene(int num_targets, int detections_per_cycle)
      : num_targets_(num_targets), dets_per_scan_(std::max(1, detections_per_cycle / 5)) {
    // Five radars: front long range and four corners (the paper's vehicle).
    const double deg = kPiD / 180.0;
    mounts_[0] = mount(1, 3.6, 0.0, 0.0, 45.0 * deg, 100.0);
    mounts_[1] = mount(2, 3.4, 0.8, 45.0 * deg, 75.0 * deg, 80.0);
    mounts_[2] = mount(3, 3.4, -0.8, -45.0 * deg, 75.0 * deg, 80.0);
    mounts_[3] = mount(4, -0.8, 0.8, 135.0 * deg, 75.0 * deg, 80.0);
    mounts_[4] = mount(5, -0.8, -0.8, -135.0 * deg, 75.0 * deg, 80.0);
  }

  /// Scan k of the sequence: radar k % 5, staggered by a fifth of the cycle.
  RadarScanData scan(long k) const {
    RadarScanData s;
    s.timestamp_us = 1000000 + k * (kScanPeriodUs / 5);
    s.sensor = mounts_[k % 5];
    const double t = static_cast<double>(s.timestamp_us) * 1e-6;
    s.ego = egoAt(t);
    std::vector<Point> pts;
    worldPoints(t, pts);
    // Points in the sensor's FOV and range, then an even deterministic subsample.
    const double c = std::cos(s.ego.yaw_rad), sn = std::sin(s.ego.yaw_rad);
    const double sx = s.ego.x_m + c * s.sensor.x_m - sn * s.sensor.y_m;
    const double sy = s.ego.y_m + sn * s.sensor.x_m + c * s.sensor.y_m;
    const double syaw = s.ego.yaw_rad + s.sensor.yaw_rad;
    std::vector<Detection> vis;
    for (const Point& p : pts) {
      const double lx = p.x - sx, ly = p.y - sy;
      const double r = std::hypot(lx, ly);
      if (r < s.sensor.min_range_m + 0.5 || r > s.sensor.max_range_m - 1.0) continue;
      const double az = std::remainder(std::atan2(ly, lx) - syaw, 2.0 * kPiD);
      if (std::fabs(az) > s.sensor.fov_half_rad) continue;
      Detection d;
      const double dx = p.x - s.ego.x_m, dy = p.y - s.ego.y_m;
      d.x_m = c * dx + sn * dy;
      d.y_m = -sn * dx + c * dy;
      d.range_m = r;
      d.azimuth_rad = az;
      d.range_rate_compensated_mps = (p.vx * lx + p.vy * ly) / r;
      d.range_rate_mps = d.range_rate_compensated_mps;
      d.rcs_dbsm = p.rcs;
      vis.push_back(d);
    }
    const std::size_t want = static_cast<std::size_t>(dets_per_scan_);
    if (vis.size() <= want) {
      s.detections = vis;
    } else {
      // Rotate the phase with k so successive scans see different points of the same surfaces.
      const std::size_t n = vis.size();
      for (std::size_t i = 0; i < want; ++i) {
        s.detections.push_back(vis[(i * n / want + static_cast<std::size_t>(k) * 7) % n]);
      }
    }
    return s;
  }

  static EgoState egoAt(double t) {
    EgoState e;
    // 8 m/s with a slow weave (turning both ways).
    e.x_m = 8.0 * t;
    e.y_m = 3.0 * std::sin(0.15 * t);
    e.yaw_rad = std::atan2(3.0 * 0.15 * std::cos(0.15 * t), 8.0);
    e.vx_mps = 8.0;
    return e;
  }

 private:
  static SensorMount mount(int id, double x, double y, double yaw, double fov_half, double range) {
    SensorMount m;
    m.id = id;
    m.x_m = x;
    m.y_m = y;
    m.yaw_rad = yaw;
    m.fov_half_rad = fov_half;
    m.max_range_m = range;
    m.min_range_m = 0.5;
    return m;
  }

  static void segment(std::vector<Point>& out, double x0, double y0, double x1, double y1,
                      double step, double vx, double vy, double rcs) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int n = std::max(1, static_cast<int>(len / step));
    for (int i = 0; i <= n; ++i) {
      const double a = static_cast<double>(i) / n;
      out.push_back({x0 + a * (x1 - x0), y0 + a * (y1 - y0), vx, vy, rcs});
    }
  }

  void worldPoints(double t, std::vector<Point>& out) const {
    const double ex = 8.0 * t;
    // Walls along the road at y = +-12 m (with gaps every 40 m), building faces further out,
    // poles every 15 m; only what is near the ego.
    const double x0 = std::floor((ex - 120.0) / 40.0) * 40.0;
    for (double x = x0; x < ex + 120.0; x += 40.0) {
      segment(out, x, 12.0, x + 30.0, 12.0, 0.4, 0, 0, 5.0);
      segment(out, x + 5.0, -12.0, x + 35.0, -12.0, 0.4, 0, 0, 5.0);
      segment(out, x + 10.0, 30.0, x + 10.0, 45.0, 0.5, 0, 0, 10.0);
      segment(out, x + 20.0, -28.0, x + 20.0, -40.0, 0.5, 0, 0, 10.0);
    }
    for (double x = std::floor((ex - 120.0) / 15.0) * 15.0; x < ex + 120.0; x += 15.0) {
      out.push_back({x, 9.5, 0, 0, 0.0});
      out.push_back({x + 7.0, -9.5, 0, 0, 0.0});
    }
    // Moving targets: oncoming and same-direction cars in lanes, a few crossing.
    for (int i = 0; i < num_targets_; ++i) {
      const int kind = i % 4;
      const double ph = 37.0 * i;
      double cx = 0, cy = 0, vx = 0, vy = 0;
      if (kind == 0) {  // oncoming
        vx = -10.0;
        cx = ex + 80.0 - std::fmod(18.0 * t + ph, 160.0);
        cy = 4.0 + 0.3 * (i % 3);
      } else if (kind == 1) {  // same direction, slower
        vx = 5.0;
        cx = ex - 60.0 + std::fmod(3.0 * t + ph, 120.0);
        cy = -3.5 - 0.3 * (i % 3);
      } else if (kind == 2) {  // crossing
        vy = (i % 8 < 4) ? 8.0 : -8.0;
        cx = ex + 15.0 + std::fmod(ph, 40.0);
        cy = -40.0 + std::fmod(8.0 * t + ph, 80.0);
        if (vy < 0) cy = -cy;
      } else {  // pedestrians on the pavement
        vx = 1.4;
        cx = ex - 40.0 + std::fmod(ph + 6.6 * t, 80.0);
        cy = (i % 8 < 4) ? 10.5 : -10.5;
      }
      const double hl = kind == 3 ? 0.3 : 2.2, hw = kind == 3 ? 0.3 : 0.9;
      const bool along_y = kind == 2;
      const double ax = along_y ? hw : hl, ay = along_y ? hl : hw;
      const double rcs = kind == 3 ? -5.0 : 8.0;
      segment(out, cx - ax, cy - ay, cx + ax, cy - ay, 0.3, vx, vy, rcs);
      segment(out, cx - ax, cy + ay, cx + ax, cy + ay, 0.3, vx, vy, rcs);
      segment(out, cx - ax, cy - ay, cx - ax, cy + ay, 0.3, vx, vy, rcs);
      segment(out, cx + ax, cy - ay, cx + ax, cy + ay, 0.3, vx, vy, rcs);
    }
  }

  int num_targets_;
  int dets_per_scan_;
  SensorMount mounts_[5];
};

DogmParams paramsFor(double size_m) {
  DogmParams p = DogmParams::fromYamlFile(RDOGM_BENCH_CONFIG);
  p.grid.size_m = size_m;
  return p;
}

/// Warm state; the scans to come are generated outside the timed region.
struct Fixture {
  Fixture(double size_m, int targets, int dets_per_cycle, int warm_cycles = 40)
      : scene(targets, dets_per_cycle), filter(paramsFor(size_m), 7) {
    const long warm = 5L * warm_cycles;
    for (long k = 0; k < warm; ++k) filter.update(scene.scan(k));
    next = warm;
  }
  /// The five scans of the next cycle.
  void prepareCycle() {
    for (int s = 0; s < 5; ++s) cycle[s] = scene.scan(next++);
  }
  Scene scene;
  DogmFilter filter;
  RadarScanData cycle[5];
  long next = 0;
};

void reportState(benchmark::State& st, const Fixture& f, double dets) {
  st.counters["particles"] = static_cast<double>(f.filter.numParticles());
  st.counters["dets_per_cycle"] = dets;
  st.counters["cells"] = static_cast<double>(f.filter.geometry().numCells());
}

// One full cycle = five scans (one per radar).
void runCycle(benchmark::State& st, double size_m, int targets, int dets_per_cycle) {
  Fixture f(size_m, targets, dets_per_cycle);
  double dets = 0.0, n = 0.0;
  for (auto _ : st) {
    st.PauseTiming();
    f.prepareCycle();
    st.ResumeTiming();
    for (int s = 0; s < 5; ++s) {
      const UpdateResult r = f.filter.update(f.cycle[s]);
      dets += static_cast<double>(r.detections_used);
      benchmark::DoNotOptimize(r.num_particles);
    }
    n += 1.0;
  }
  reportState(st, f, n > 0 ? dets / n : 0.0);
}

void BM_Cycle_Paper(benchmark::State& st) { runCycle(st, 100.0, kPaperTargets, 1000); }
void BM_Cycle_Large(benchmark::State& st) { runCycle(st, 200.0, kLargeTargets, 1000); }

// The bandwidth floor: a plain copy of one full per-cell state (four float arrays + three u8
// history arrays) of the paper grid.
void BM_GridStateCopy_Paper(benchmark::State& st) {
  CellGrid a, b;
  a.resize(500, 500);
  b.resize(500, 500);
  for (auto _ : st) {
    b.p_unknown = a.p_unknown;
    b.p_free = a.p_free;
    b.p_static = a.p_static;
    b.p_dynamic = a.p_dynamic;
    b.free_run = a.free_run;
    b.static_run = a.static_run;
    b.free_before = a.free_before;
    benchmark::DoNotOptimize(b.p_dynamic.data());
    benchmark::ClobberMemory();
  }
  st.SetBytesProcessed(st.iterations() * 500 * 500 * (4 * 4 + 3));
}

// ---- steps (paper scale). Step groups of the filter, timed inside update() ----
enum class Group { kPredict, kIsm, kState, kParticles };
void runGroup(benchmark::State& st, Group g) {
  Fixture f(100.0, kPaperTargets, 1000);
  int s = 5;
  for (auto _ : st) {
    if (s == 5) {
      f.prepareCycle();
      s = 0;
    }
    const UpdateResult r = f.filter.update(f.cycle[s++]);
    double ms = 0.0;
    switch (g) {
      case Group::kPredict:
        ms = r.time.predict_ms;
        break;
      case Group::kIsm:
        ms = r.time.ism_ms;
        break;
      case Group::kState:
        ms = r.time.state_ms;
        break;
      case Group::kParticles:
        ms = r.time.particles_ms;
        break;
    }
    st.SetIterationTime(ms * 1e-3);
  }
  reportState(st, f, 0.0);
}
/// Eq. 17, particle motion, grid shift, re-bucketing (per scan).
void BM_Step_Prediction(benchmark::State& st) { runGroup(st, Group::kPredict); }
/// Detections to world, RCS, Radar-FOV ISM (per scan).
void BM_Step_IsmGroup(benchmark::State& st) { runGroup(st, Group::kIsm); }
/// Cell states, correction, update, Dynablox (per scan).
void BM_Step_StateGroup(benchmark::State& st) { runGroup(st, Group::kState); }
/// Eq. 16, births, resampling (per scan).
void BM_Step_ParticlesGroup(benchmark::State& st) { runGroup(st, Group::kParticles); }

// ---- single steps on a frozen warm state (public components, one scan's input) ----
struct StepInput {
  StepInput() : f(100.0, kPaperTargets, 1000), p(f.filter.params()), ism(p.ism), model(p.state) {
    f.prepareCycle();
    scan = f.cycle[0];
    f.filter.update(scan);  // the filter's state after this scan; re-run the steps on it
    grid = f.filter.cells();
    particles = f.filter.particles();
    pose = sensorWorldPose(scan.ego, scan.sensor);
    for (const Detection& d : scan.detections) {
      double xw = 0, yw = 0;
      vehicleToWorld(scan.ego, d.x_m, d.y_m, xw, yw);
      const double rx = xw - pose.x_m, ry = yw - pose.y_m;
      dets.push(xw, yw, static_cast<float>(std::hypot(rx, ry)),
                static_cast<float>(std::remainder(std::atan2(ry, rx) - pose.yaw_rad, 2 * kPiD)),
                static_cast<float>(d.range_rate_compensated_mps), static_cast<float>(d.rcs_dbsm));
    }
    CellStateModel::normaliseRcs(dets.rcs_dbsm.data(), dets.size(), dets.rcs_norm.data());
    const GridGeometry& g = f.filter.geometry();
    index.build(dets, g.origin_x_m, g.origin_y_m, g.width * g.resolution_m,
                std::max(1.0, p.ism.distance_gate_m));
    ism.compute(g, pose, scan.sensor, dets, index, meas);
    model.compute(meas, dets, grid, scan.sensor.range_rate_std_mps);
  }
  Fixture f;
  DogmParams p;
  RadarScanData scan;
  CellGrid grid;
  ParticleSet particles;
  SensorPose pose;
  DetectionSet dets;
  DetectionIndex index;
  MeasurementGrid meas;
  RadarFovIsm ism;
  CellStateModel model;
};

void BM_Step_Ism(benchmark::State& st) {
  StepInput in;
  for (auto _ : st) {
    in.ism.compute(in.f.filter.geometry(), in.pose, in.scan.sensor, in.dets, in.index, in.meas);
    benchmark::DoNotOptimize(in.meas.size());
  }
  st.counters["measured_cells"] = static_cast<double>(in.meas.size());
}
void BM_Step_CellStates(benchmark::State& st) {
  StepInput in;
  for (auto _ : st) {
    in.model.compute(in.meas, in.dets, in.grid, in.scan.sensor.range_rate_std_mps);
    benchmark::DoNotOptimize(in.meas.m_d.data());
  }
}
void BM_Step_Correction(benchmark::State& st) {
  StepInput in;
  StateCorrection corr(in.p.correction);
  for (auto _ : st) {
    st.PauseTiming();
    MeasurementGrid m = in.meas;
    st.ResumeTiming();
    benchmark::DoNotOptimize(corr.apply(m, in.particles));
  }
}
void BM_Step_GridUpdate(benchmark::State& st) {
  StepInput in;
  for (auto _ : st) {
    updateGrid(in.meas, in.grid, in.p.time.min_state_probability);
    benchmark::DoNotOptimize(in.grid.p_dynamic.data());
  }
}
void BM_Step_Dynablox(benchmark::State& st) {
  StepInput in;
  FalseStaticDetector db(in.p.dynablox);
  std::vector<std::int32_t> conv;
  conv.reserve(in.meas.size());
  for (auto _ : st) {
    conv.clear();
    benchmark::DoNotOptimize(db.apply(in.meas, in.grid, &conv));
  }
}
void BM_Step_Resample(benchmark::State& st) {
  StepInput in;
  Rng rng(3);
  for (auto _ : st) {
    st.PauseTiming();
    ParticleSet ps = in.particles;
    st.ResumeTiming();
    ps.resamplePerCell(in.grid.p_dynamic.data(), in.p.particles.max_per_cell,
                       in.p.particles.min_cell_dynamic, rng);
    benchmark::DoNotOptimize(ps.size());
  }
  st.counters["particles"] = static_cast<double>(in.particles.size());
}
void BM_Step_Snapshot(benchmark::State& st) {
  Fixture f(100.0, kPaperTargets, 1000);
  GridSnapshot snap;
  f.filter.snapshot(snap);
  for (auto _ : st) {
    f.filter.snapshot(snap);
    benchmark::DoNotOptimize(snap.p_dynamic.data());
  }
}

// ---- sweep: grid side (m at 0.2 m), detections per cycle, moving targets (drive particles) ----
void BM_Sweep(benchmark::State& st) {
  runCycle(st, static_cast<double>(st.range(0)), static_cast<int>(st.range(2)),
           static_cast<int>(st.range(1)));
}

}  // namespace

BENCHMARK(BM_Cycle_Paper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Large)->Unit(benchmark::kMillisecond);
// Fixed work (same iterations every run) for instruction counts under callgrind.
BENCHMARK(BM_Cycle_Paper)
    ->Name("BM_Cycle_Paper_Fixed20")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridStateCopy_Paper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_Prediction)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_IsmGroup)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_StateGroup)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_ParticlesGroup)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_Ism)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_CellStates)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_Correction)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_GridUpdate)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_Dynablox)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_Resample)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Step_Snapshot)->Unit(benchmark::kMillisecond);
// {grid side m, detections per cycle, moving targets}
BENCHMARK(BM_Sweep)
    ->Args({50, 1000, 2})
    ->Args({100, 1000, 2})
    ->Args({200, 1000, 2})
    ->Args({100, 100, 2})
    ->Args({100, 10000, 2})
    ->Args({100, 1000, 1})
    ->Args({100, 1000, 10})
    ->Unit(benchmark::kMillisecond);

}  // namespace rdogm::dogm

BENCHMARK_MAIN();
