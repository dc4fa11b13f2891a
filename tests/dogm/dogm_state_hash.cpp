// dogm_state_hash: runs the DOGM over a deterministic input and prints a hash of the filter state
// (cells, Dynablox history, particles, snapshot) at checkpoints. A change of *how* the filter
// computes (speed work) must leave every line of the output unchanged for a fixed seed.
//
//   dogm_state_hash                      the dogm_bench scene: paper and large scale, both modes
//   dogm_state_hash --dataset DIR [--mode radar_centric|hsbof_rs] [--every N]
//                                        every sequence of a RadarScenes-layout dataset
#include <algorithm>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_scene.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"

namespace {

using rdogm::GridSnapshot;
using rdogm::dogm::DogmFilter;
using rdogm::dogm::DogmParams;
using rdogm::dogm::Mode;

// FNV-1a over raw bytes (bit patterns of the floats: exact equality, -0.0 != 0.0).
struct Hash {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ULL;
    }
  }
  template <typename T>
  void vec(const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    bytes(&n, sizeof n);
    if (n) bytes(v.data(), sizeof(T) * v.size());
  }
  template <typename T>
  void pod(const T& v) {
    bytes(&v, sizeof v);
  }
};

struct Totals {
  std::uint64_t measured = 0, corrected = 0, false_static = 0, born = 0, refused = 0;
  void add(const rdogm::dogm::UpdateResult& r) {
    measured += r.measured_cells;
    corrected += r.corrected_cells;
    false_static += r.false_static_cells;
    born += r.particles_born;
    refused += r.births_refused;
  }
};

void print(const char* tag, long step, const DogmFilter& f, const Totals& t, GridSnapshot& snap) {
  Hash cells, parts, sn;
  const auto& c = f.cells();
  cells.vec(c.p_unknown);
  cells.vec(c.p_free);
  cells.vec(c.p_static);
  cells.vec(c.p_dynamic);
  cells.vec(c.free_run);
  cells.vec(c.static_run);
  cells.vec(c.free_before);
  cells.vec(c.history_erased);
  cells.pod(f.geometry().origin_x_m);
  cells.pod(f.geometry().origin_y_m);
  const auto& p = f.particles();
  parts.vec(p.x_m);
  parts.vec(p.y_m);
  parts.vec(p.vx_mps);
  parts.vec(p.vy_mps);
  parts.vec(p.weight);
  parts.vec(p.birth_us);
  parts.vec(p.cell);
  parts.vec(p.occupiedCells());
  f.snapshot(snap);
  sn.vec(snap.p_unknown);
  sn.vec(snap.p_free);
  sn.vec(snap.p_static);
  sn.vec(snap.p_dynamic);
  sn.vec(snap.vel_cells);
  sn.vec(snap.mean_vx);
  sn.vec(snap.mean_vy);
  sn.vec(snap.var_vx);
  sn.vec(snap.var_vy);
  sn.vec(snap.cov_vxy);
  std::printf("%-24s %6ld particles %7zu cells %016" PRIx64 " particles %016" PRIx64
              " snapshot %016" PRIx64 " | meas %" PRIu64 " corr %" PRIu64 " fs %" PRIu64
              " born %" PRIu64 " refused %" PRIu64 "\n",
              tag, step, f.numParticles(), cells.h, parts.h, sn.h, t.measured, t.corrected,
              t.false_static, t.born, t.refused);
}

DogmParams baseParams(const std::string& config, Mode mode) {
  DogmParams p = DogmParams::fromYamlFile(config);
  p.applyMode(mode);
  return p;
}

void runScene(const std::string& config, const char* tag, Mode mode, double size_m, int targets,
              int cycles) {
  DogmParams p = baseParams(config, mode);
  p.grid.size_m = size_m;
  DogmFilter f(p, 7);
  rdogm::dogm::bench::Scene scene(targets, 1000);
  Totals t;
  GridSnapshot snap;
  for (long k = 0; k < 5L * cycles; ++k) {
    t.add(f.update(scene.scan(k)));
    if ((k + 1) % 50 == 0) print(tag, k + 1, f, t, snap);
  }
}

int runDataset(const std::string& config, const std::string& dir, Mode mode, long every) {
  namespace rs = rdogm::radarscenes;
  const rs::Dataset ds = rs::Dataset::open(dir);
  for (const std::string& seq : ds.sequenceNames("all")) {
    rs::SequenceReader reader = rs::SequenceReader::open(ds, seq);
    DogmFilter f(baseParams(config, mode), 1);
    rs::ScanRecord rec;
    Totals t;
    GridSnapshot snap;
    long k = 0;
    while (reader.next(rec)) {
      t.add(f.update(rec.scan));
      if (++k % every == 0) print(seq.c_str(), k, f, t, snap);
    }
    print(seq.c_str(), k, f, t, snap);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dataset, config = RDOGM_HASH_CONFIG;
  Mode mode = Mode::kRadarCentric;
  long every = 500;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dataset" && i + 1 < argc) {
      dataset = argv[++i];
    } else if (a == "--config" && i + 1 < argc) {
      config = argv[++i];
    } else if (a == "--every" && i + 1 < argc) {
      every = std::max(1L, std::atol(argv[++i]));
    } else if (a == "--mode" && i + 1 < argc) {
      const std::string m = argv[++i];
      mode = m == "hsbof_rs" ? Mode::kHsbofRs : Mode::kRadarCentric;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--dataset DIR [--mode radar_centric|hsbof_rs] [--every N]] "
                   "[--config dogm.yaml]\n",
                   argv[0]);
      return 2;
    }
  }
  if (!dataset.empty()) return runDataset(config, dataset, mode, every);
  runScene(config, "paper/radar_centric", Mode::kRadarCentric, 100.0, 2, 60);
  runScene(config, "paper/hsbof_rs", Mode::kHsbofRs, 100.0, 2, 60);
  runScene(config, "small/radar_centric", Mode::kRadarCentric, 50.0, 1, 40);
  runScene(config, "large/radar_centric", Mode::kRadarCentric, 200.0, 10, 30);
  return 0;
}
