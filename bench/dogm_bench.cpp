// dogm_bench: a full DOGM cycle at the paper's and a large scale, the whole pipeline (filter and
// object extraction, rdogm::dogm::Pipeline, as dogm_node and dogm_eval run it), the
// memory-bandwidth floor, one benchmark per step and a grid / detections / particles sweep. The
// input is a synthetic urban-ish scene generated deterministically here (walls, poles, moving
// targets, five radars at staggered times, ego driving and turning); every benchmark is warmed up
// before timing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bench_scene.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/dogm/object_extractor.hpp"
#include "rdogm/dogm/pipeline.hpp"

namespace rdogm::dogm {
namespace {

using bench::kPiD;
using bench::Scene;
constexpr int kPaperTargets = 2;   // steady state about 10k particles
constexpr int kLargeTargets = 10;  // about 100k particles

/// The config as is, with another grid size, (when > 0) another particle cap and (when > 0)
/// another compute.threads.
DogmParams paramsFor(double size_m, std::uint32_t max_particles = 0, int threads = 0) {
  DogmParams p = DogmParams::fromYamlFile(RDOGM_BENCH_CONFIG);
  p.grid.size_m = size_m;
  if (max_particles > 0) p.particles.max_particles = max_particles;
  if (threads > 0) p.compute.threads = threads;
  return p;
}

/// Warm state; the scans to come are generated outside the timed region.
struct Fixture {
  Fixture(double size_m, int targets, int dets_per_cycle, int warm_cycles = 40,
          std::uint32_t max_particles = 0, int threads = 0)
      : scene(targets, dets_per_cycle), filter(paramsFor(size_m, max_particles, threads), 7) {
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

// One full cycle = five scans (one per radar). With `groups`, the filter's own step times per
// cycle (ms, wall, summed over the five scans) and the measured cells become counters.
void runCycle(benchmark::State& st, double size_m, int targets, int dets_per_cycle,
              std::uint32_t max_particles = 0, bool groups = false, int threads = 0) {
  Fixture f(size_m, targets, dets_per_cycle, 40, max_particles, threads);
  double dets = 0.0, n = 0.0, meas = 0.0;
  StepTimes t;
  for (auto _ : st) {
    st.PauseTiming();
    f.prepareCycle();
    st.ResumeTiming();
    for (int s = 0; s < 5; ++s) {
      const UpdateResult r = f.filter.update(f.cycle[s]);
      dets += static_cast<double>(r.detections_used);
      meas += static_cast<double>(r.measured_cells);
      t.predict_ms += r.time.predict_ms;
      t.ism_ms += r.time.ism_ms;
      t.state_ms += r.time.state_ms;
      t.particles_ms += r.time.particles_ms;
      benchmark::DoNotOptimize(r.num_particles);
    }
    n += 1.0;
  }
  n = std::max(n, 1.0);
  reportState(st, f, dets / n);
  if (groups) {
    st.counters["meas_cells"] = meas / n;
    st.counters["predict_ms"] = t.predict_ms / n;
    st.counters["ism_ms"] = t.ism_ms / n;
    st.counters["state_ms"] = t.state_ms / n;
    st.counters["particles_ms"] = t.particles_ms / n;
  }
}

void BM_Cycle_Paper(benchmark::State& st) { runCycle(st, 100.0, kPaperTargets, 1000, 0, true); }
void BM_Cycle_Large(benchmark::State& st) { runCycle(st, 200.0, kLargeTargets, 1000, 0, true); }
// compute.threads 2 (the prediction beside the ISM; the same results): wall time is the measure.
void BM_Cycle_Paper_Threads2(benchmark::State& st) {
  runCycle(st, 100.0, kPaperTargets, 1000, 0, true, 2);
}
void BM_Cycle_Large_Threads2(benchmark::State& st) {
  runCycle(st, 200.0, kLargeTargets, 1000, 0, true, 2);
}

// The pipeline of dogm_node and dogm_eval at the paper's scale: five scans, each with the filter
// update and the object extraction of its state (HDBSCAN* over the particles of dynamic cells).
void BM_Pipeline_Paper(benchmark::State& st) {
  Scene scene(kPaperTargets, 1000);
  Pipeline pipeline(paramsFor(100.0), ObjectParams::fromYamlFile(RDOGM_BENCH_OBJECTS_CONFIG), 7);
  long next = 0;
  for (; next < 5L * 40; ++next) pipeline.process(scene.scan(next));
  RadarScanData cycle[5];
  double n = 0.0, update_ms = 0.0, extract_ms = 0.0, objects = 0.0;
  for (auto _ : st) {
    st.PauseTiming();
    for (auto& scan : cycle) scan = scene.scan(next++);
    st.ResumeTiming();
    for (const auto& scan : cycle) {
      const ScanOutcome& r = pipeline.process(scan);
      update_ms += r.update_ms;
      extract_ms += pipeline.lastExtractMs();
      objects += static_cast<double>(pipeline.objects().size());
      benchmark::DoNotOptimize(pipeline.objects().data());
    }
    n += 1.0;
  }
  n = std::max(n, 1.0);
  st.counters["particles"] = static_cast<double>(pipeline.filter().numParticles());
  st.counters["update_ms"] = update_ms / n;
  st.counters["extract_ms"] = extract_ms / n;
  st.counters["objects_per_scan"] = objects / (5.0 * n);
}

// Object extraction alone (ObjectExtractor::finish, one thread) on the filter state after each
// cycle: HDBSCAN* over the cells of the dynamic grid weighed by their particles (cluster.unit
// cells, shipped) or over the particles themselves (cluster.unit particles, up to max_points).
// `targets` moving targets: 2 gives about 10k clustered particles, 4 about 20k.
void runExtraction(benchmark::State& st, ClusterUnit unit, int targets) {
  Fixture f(100.0, targets, 1000);
  ObjectParams op = ObjectParams::fromYamlFile(RDOGM_BENCH_OBJECTS_CONFIG);
  op.cluster.unit = unit;
  ObjectExtractor ex(op);
  ExtractionInput in;
  auto advance = [&] {
    f.prepareCycle();
    for (const auto& scan : f.cycle) f.filter.update(scan);
    ex.gather(f.filter, f.cycle[4].timestamp_us, in);
  };
  for (int k = 0; k < 10; ++k) {  // tracks and their motion proof settle
    advance();
    ex.finish(in);
  }
  double n = 0.0, particles = 0.0, cells = 0.0, clusters = 0.0, objects = 0.0;
  for (auto _ : st) {
    st.PauseTiming();
    advance();
    st.ResumeTiming();
    const auto& out = ex.finish(in);
    benchmark::DoNotOptimize(out.data());
    n += 1.0;
    particles += static_cast<double>(ex.lastStats().clustered_particles);
    cells += static_cast<double>(ex.lastStats().dynamic_cells);
    clusters += static_cast<double>(ex.lastStats().clusters);
    objects += static_cast<double>(out.size());
  }
  n = std::max(n, 1.0);
  st.counters["particles"] = particles / n;
  st.counters["dynamic_cells"] = cells / n;
  st.counters["clusters"] = clusters / n;
  st.counters["objects"] = objects / n;
}
void BM_Extraction_Cells(benchmark::State& st) {
  runExtraction(st, ClusterUnit::kCells, static_cast<int>(st.range(0)));
}
void BM_Extraction_Particles(benchmark::State& st) {
  runExtraction(st, ClusterUnit::kParticles, static_cast<int>(st.range(0)));
}

// ObjectExtractor::gather alone (the part of the extraction on the filter's thread) on the
// filter state after each paper cycle, two moving targets: with the shipped objects config
// (arg 1: the vacated proof's bitmap of recently occupied cells over the whole grid) and with
// tracking.vacate_window_s 0 (arg 0).
void BM_Gather_Paper(benchmark::State& st) {
  Fixture f(100.0, 2, 1000);
  ObjectParams op = ObjectParams::fromYamlFile(RDOGM_BENCH_OBJECTS_CONFIG);
  if (st.range(0) == 0) op.tracking.vacate_window_s = 0.0;
  ObjectExtractor ex(op);
  ExtractionInput in;
  for (int k = 0; k < 10; ++k) {
    f.prepareCycle();
    for (const auto& scan : f.cycle) f.filter.update(scan);
  }
  for (auto _ : st) {
    st.PauseTiming();
    f.prepareCycle();
    for (const auto& scan : f.cycle) f.filter.update(scan);
    st.ResumeTiming();
    ex.gather(f.filter, f.cycle[4].timestamp_us, in);
    benchmark::DoNotOptimize(in.points.data());
  }
  st.counters["particles"] = static_cast<double>(in.points.size());
}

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
    updateGrid(in.meas, in.grid, in.p.time.min_state_probability, in.p.state.conflict_to_unknown,
               in.p.state.free_to_dynamic);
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
// The floor of one scan update: read and write the per-cell state (four probabilities, three
// history counters) of exactly the cells that scan measures (its measurement grid, paper scale),
// with a trivial update (the states renormalised), in the order the ISM lists them.
void BM_MeasuredCellsFloor_Paper(benchmark::State& st) {
  StepInput in;
  CellGrid& g = in.grid;
  for (auto _ : st) {
    for (std::size_t k = 0; k < in.meas.size(); ++k) {
      const int c = in.meas.cell[k];
      const float u = g.p_unknown[c], f = g.p_free[c], s = g.p_static[c], d = g.p_dynamic[c];
      const float inv = 1.0f / (u + f + s + d);
      g.p_unknown[c] = u * inv;
      g.p_free[c] = f * inv;
      g.p_static[c] = s * inv;
      g.p_dynamic[c] = d * inv;
      g.free_run[c] = static_cast<std::uint8_t>(g.free_run[c] + 1);
      g.static_run[c] = static_cast<std::uint8_t>(g.static_run[c] ^ 1);
      g.free_before[c] = g.free_run[c];
    }
    benchmark::DoNotOptimize(g.p_dynamic.data());
    benchmark::ClobberMemory();
  }
  st.counters["measured_cells"] = static_cast<double>(in.meas.size());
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

// ---- scaling: grid side (m at 0.2 m), detections per cycle, particles ----
// Ten moving targets would feed about 130k particles; the particle cap (particles.max_particles,
// births beyond it refused) sets the count. Counters: the filter's step times per cycle.
void BM_Scale(benchmark::State& st) {
  runCycle(st, static_cast<double>(st.range(0)), 10, static_cast<int>(st.range(1)),
           static_cast<std::uint32_t>(st.range(2)), true);
}

}  // namespace

BENCHMARK(BM_Cycle_Paper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Large)->Unit(benchmark::kMillisecond);
// Fixed work (the same cycles in every run): instruction counts under callgrind, before/after.
BENCHMARK(BM_Cycle_Paper)
    ->Name("BM_Cycle_Paper_Fixed20")
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Large)
    ->Name("BM_Cycle_Large_Fixed10")
    ->Iterations(10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Paper_Threads2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Large_Threads2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cycle_Paper_Threads2)
    ->Name("BM_Cycle_Paper_Threads2_Fixed20")
    ->Iterations(20)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pipeline_Paper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Extraction_Cells)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Extraction_Particles)->Arg(2)->Arg(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Gather_Paper)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GridStateCopy_Paper)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeasuredCellsFloor_Paper)->Unit(benchmark::kMillisecond);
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
// {grid side m, detections per cycle, particle cap}: one axis at a time from 500^2 / 1000 / 10k,
// and the largest combination.
BENCHMARK(BM_Scale)
    ->ArgNames({"grid_m", "dets", "particles"})
    ->Args({50, 1000, 10000})
    ->Args({100, 1000, 10000})
    ->Args({200, 1000, 10000})
    ->Args({100, 100, 10000})
    ->Args({100, 10000, 10000})
    ->Args({100, 1000, 1000})
    ->Args({100, 1000, 100000})
    ->Args({200, 10000, 100000})
    ->Unit(benchmark::kMillisecond);

}  // namespace rdogm::dogm

BENCHMARK_MAIN();
