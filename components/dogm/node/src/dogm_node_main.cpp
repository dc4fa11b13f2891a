// dogm_node: the DOGM component. RadarScan in (rt/radar/scan); after every update the grid
// (rt/dogm/grid), the objects (rt/dogm/objects) and their rviz2 markers (rt/dogm/markers), and at
// a configurable rate the ROS 2 occupancy view (rt/dogm/occupancy).
// --timing-csv FILE: one row per processed scan with the steady-clock (CLOCK_MONOTONIC, shared by
// every process of the host) time of each stage, for dogm_wire_bench (docs/performance.md). Stage
// order: taken, converted, updated, snapshot, grid_msg, grid_written, [occupancy_written when due],
// extracted, objects_written.
// Two threads: the main thread takes a scan, updates the filter, publishes the grid (and the
// occupancy view when due) and hands a copy of what the object extraction needs
// (ObjectExtractor::gather) to the extraction worker through a bounded queue; the worker extracts
// (ObjectExtractor::finish) and publishes the objects and markers, in scan order. So the grid of a
// scan does not wait for the previous scan's extraction. Lossless: when the worker is behind, the
// main thread waits for a free slot (counted: "extraction waits" in the status line).
// Thin node: it reads parameters, converts messages with rdogm_convert and calls the core.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/shutdown.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/dogm/object_extractor.hpp"
#include "rdogm/dogm/object_params.hpp"
#include "rdogm/dogm/params.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/DynamicObjectArrayPubSubTypes.h"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

#ifndef RDOGM_CONFIG_DIR
#define RDOGM_CONFIG_DIR "config"
#endif

namespace {

using Clock = std::chrono::steady_clock;

int fail(const std::string& message) {
  std::fprintf(stderr, "dogm_node: %s\n", message.c_str());
  return 2;
}

/// Counters of one log period and of the whole run (main thread).
struct Stats {
  std::uint64_t scans = 0, grids = 0, invalid_msgs = 0, skipped_backwards = 0, resets = 0,
                rejected_detections = 0, decimated_detections = 0, extraction_waits = 0;
  std::vector<double> cycle_ms;    ///< filter update
  std::vector<double> publish_ms;  ///< snapshot, conversions and writes of grid and views, gather
};

/// Counters of one log period (extraction worker).
struct WorkerStats {
  std::uint64_t frames = 0, objects = 0;
  std::vector<double> extract_ms;  ///< ObjectExtractor::finish (HDBSCAN*, clusters, tracking)
  std::vector<double> publish_ms;  ///< conversions and writes of objects and markers
};

std::int64_t steadyNs(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

/// Stage times of one processed scan (Clock, ns since its epoch); 0 where a stage did not run.
struct ScanTiming {
  std::int64_t stamp_us = 0;
  std::int64_t taken = 0, converted = 0, updated = 0, extracted = 0, snapshot = 0, grid_msg = 0,
               grid_written = 0, objects_written = 0, occupancy_written = 0;
  std::size_t detections = 0, particles = 0;
};

/// Appends one CSV row per processed scan, in scan order. A row has two parts: the main thread's
/// (completed when its occupancy view was written or the next scan arrives) and, for a scan whose
/// objects are extracted, the worker's (extracted, objects_written; completed when the objects
/// were written). The row is written when both are complete. The main thread writes its fields of
/// current() without the lock (the worker reads a row only once the main part is closed, under the
/// lock), the worker writes its fields through workerDone().
class TimingLog {
 public:
  /// More rows than can be open at once: the current one + one per hand-off queue slot.
  static constexpr std::size_t kRing = 8;

  bool open(const std::string& path) {
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) return false;
    std::fprintf(file_,
                 "stamp_us,taken_ns,converted_ns,updated_ns,extracted_ns,snapshot_ns,grid_msg_ns,"
                 "grid_written_ns,objects_written_ns,occupancy_written_ns,detections,particles\n");
    return true;
  }
  ~TimingLog() {
    flush();
    if (file_ != nullptr) std::fclose(file_);
  }
  bool enabled() const { return file_ != nullptr; }
  /// The main thread's row (scan being processed).
  ScanTiming& current() { return ring_[cur_ % kRing].t; }
  /// Sequence number of current(), for workerDone().
  std::uint64_t currentSeq() const { return cur_; }
  void begin(Clock::time_point taken) {
    if (!enabled()) return;
    flush();
    std::lock_guard<std::mutex> lock(mutex_);
    cur_ = next_++;
    Row& r = ring_[cur_ % kRing];
    r.t = ScanTiming{};
    r.t.taken = steadyNs(taken);
    r.main_open = true;
    r.worker_open = false;
  }
  /// The current row waits for the worker's part as well.
  void expectWorker() {
    if (!enabled()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    ring_[cur_ % kRing].worker_open = true;
  }
  /// The worker's part of row `seq` (worker thread).
  void workerDone(std::uint64_t seq, std::int64_t extracted, std::int64_t objects_written) {
    if (!enabled()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    Row& r = ring_[seq % kRing];
    r.t.extracted = extracted;
    r.t.objects_written = objects_written;
    r.worker_open = false;
    writeCompleteLocked();
  }
  /// Closes the main thread's part of the current row.
  void flush() {
    if (!enabled()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (next_ > cur_) ring_[cur_ % kRing].main_open = false;
    writeCompleteLocked();
  }

 private:
  struct Row {
    ScanTiming t;
    bool main_open = false, worker_open = false;
  };
  void writeCompleteLocked() {
    while (written_ < next_) {
      const Row& row = ring_[written_ % kRing];
      // A full ring cannot happen (see kRing); if it did, the oldest row goes out as it is.
      if ((row.main_open || row.worker_open) && next_ - written_ < kRing) break;
      const ScanTiming& r = row.t;
      std::fprintf(file_, "%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%zu,%zu\n",
                   static_cast<long long>(r.stamp_us), static_cast<long long>(r.taken),
                   static_cast<long long>(r.converted), static_cast<long long>(r.updated),
                   static_cast<long long>(r.extracted), static_cast<long long>(r.snapshot),
                   static_cast<long long>(r.grid_msg), static_cast<long long>(r.grid_written),
                   static_cast<long long>(r.objects_written),
                   static_cast<long long>(r.occupancy_written), r.detections, r.particles);
      ++written_;
    }
  }

  std::FILE* file_ = nullptr;
  std::mutex mutex_;
  std::array<Row, kRing> ring_{};
  std::uint64_t cur_ = 0;      ///< row of the main thread
  std::uint64_t next_ = 0;     ///< rows begun
  std::uint64_t written_ = 0;  ///< rows written (in order)
};

/// One scan's hand-off to the extraction worker.
struct ExtractionJob {
  rdogm::dogm::ExtractionInput input;
  bool reset_before = false;     ///< the filter was reset (time jump): forget the tracks first
  std::uint64_t timing_seq = 0;  ///< TimingLog row
};

/// A bounded queue of reusable ExtractionJob slots and the one thread that consumes them in order.
/// The main thread fills acquire()'s slot and submit()s it; acquire() waits while every slot is
/// taken (lossless). `process` runs on the worker thread, one job at a time, in submission order.
class ExtractionWorker {
 public:
  ExtractionWorker(std::size_t capacity, std::function<void(ExtractionJob&)> process)
      : slots_(capacity), process_(std::move(process)), thread_([this] { run(); }) {}
  ~ExtractionWorker() { stop(); }
  ExtractionWorker(const ExtractionWorker&) = delete;
  ExtractionWorker& operator=(const ExtractionWorker&) = delete;

  /// A free slot (waits for one if the worker is behind; `waited` tells whether it had to).
  ExtractionJob& acquire(bool& waited) {
    std::unique_lock<std::mutex> lock(mutex_);
    waited = count_ == slots_.size();
    free_.wait(lock, [this] { return count_ < slots_.size(); });
    return slots_[(head_ + count_) % slots_.size()];
  }
  /// Hands the slot of the last acquire() to the worker.
  void submit() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++count_;
    }
    ready_.notify_one();
  }
  /// Processes the queued jobs, then joins the worker (idempotent).
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run() {
    for (;;) {
      ExtractionJob* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return count_ > 0 || stopping_; });
        if (count_ == 0) return;  // stopping and drained
        job = &slots_[head_];
      }
      process_(*job);  // the slot stays taken while it is processed
      {
        std::lock_guard<std::mutex> lock(mutex_);
        head_ = (head_ + 1) % slots_.size();
        --count_;
      }
      free_.notify_one();
    }
  }

  std::vector<ExtractionJob> slots_;
  std::function<void(ExtractionJob&)> process_;
  std::mutex mutex_;
  std::condition_variable ready_, free_;
  std::size_t head_ = 0, count_ = 0;
  bool stopping_ = false;
  std::thread thread_;  // last: started once the rest is constructed
};

/// What writeLossless() keeps per writer.
struct LosslessWrites {
  std::atomic<std::uint64_t> given_up{0};
  std::atomic<bool> wedged{false};           // a sample was given up at shutdown
  std::atomic<Clock::rep> shutdown_seen{0};  // steady time this writer first saw the request, +1
};

/// Writes one sample to a bounded KEEP_ALL writer (rt/dogm/grid, rt/dogm/objects): retried while
/// a matched lossless reader is behind, so nothing is dropped for a slow reader. A write blocked
/// for more than 5 s is reported every 5 s (the reader that does not acknowledge is named by the
/// topic and the number of matched readers). After a shutdown request a blocked sample is retried
/// for at most 5 s more, then given up and counted: a reader that stopped acknowledging cannot
/// keep the node from stopping. Once a writer gave a sample up, its later samples are given up
/// at once (each attempt would block for max_blocking_time). Returns false when given up.
template <class W, class M>
bool writeLossless(W& writer, const M& msg, LosslessWrites& state) {
  constexpr auto kReport = std::chrono::seconds(5);
  constexpr auto kShutdownGrace = std::chrono::seconds(5);
  if (state.wedged.load() && writer.matchedReaders() > 0) {
    state.given_up.fetch_add(1);
    return false;
  }
  if (writer.write(msg)) return true;
  const auto start = Clock::now();
  auto next_report = start + kReport;
  for (;;) {
    const int readers = writer.matchedReaders();
    if (readers == 0) return true;  // nobody left to deliver to (as a write without readers)
    const auto now = Clock::now();
    if (rdogm::dds::shutdownRequested()) {
      Clock::rep seen = state.shutdown_seen.load();
      if (seen == 0) {
        const Clock::rep mine = now.time_since_epoch().count() + 1;
        seen = state.shutdown_seen.compare_exchange_strong(seen, mine) ? mine : seen;
      }
      if (now - Clock::time_point(Clock::duration(seen - 1)) > kShutdownGrace) {
        state.given_up.fetch_add(1);
        state.wedged.store(true);
        std::fprintf(stderr,
                     "dogm_node: stopping: a sample on %s given up, %d matched readers did not "
                     "acknowledge for %.1f s\n",
                     writer.topicName().c_str(), readers,
                     std::chrono::duration<double>(now - start).count());
        return false;
      }
    }
    if (now >= next_report) {
      std::fprintf(stderr, "dogm_node: write on %s blocked for %.0f s (%d matched readers)\n",
                   writer.topicName().c_str(), std::chrono::duration<double>(now - start).count(),
                   readers);
      next_report = now + kReport;
    }
    if (writer.write(msg)) return true;
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dogm_node: radar-centric dynamic occupancy grid map over Fast DDS"};
  std::string config = std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml";
  std::string objects_config = std::string(RDOGM_CONFIG_DIR) + "/objects.yaml";
  std::string mode, profiles, timing_csv;
  std::optional<int> domain;
  double occupancy_rate_hz = 2.0;
  bool no_occupancy = false;
  double log_period_s = 1.0;
  std::uint64_t seed = 1;
  app.add_option("--config", config, "DOGM parameters (YAML)");
  app.add_option("--objects-config", objects_config, "object extraction parameters (YAML)");
  app.add_option("--mode", mode, "override the config's mode")
      ->check(CLI::IsMember({"radar_centric", "hsbof_rs"}));
  std::optional<int> threads;
  app.add_option("--threads", threads,
                 "override the config's compute.threads: 2 runs the prediction beside the ISM "
                 "(same results)")
      ->check(CLI::Range(1, 2));
  app.add_option("--domain", domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles file");
  std::string secure_dir;
  app.add_option("--secure", secure_dir, rdogm::dds::kSecureOptionHelp);
  app.add_option("--occupancy-rate", occupancy_rate_hz,
                 "rate of rt/dogm/occupancy in Hz (0: after every update)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_flag("--no-occupancy", no_occupancy,
               "do not compute or publish rt/dogm/occupancy (measuring the view's cost)");
  app.add_option("--timing-csv", timing_csv,
                 "write the stage times of every processed scan to this CSV file");
  app.add_option("--log-period", log_period_s, "seconds between status lines")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--seed", seed, "random seed of the particle filter");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(e.what());
  }

  rdogm::dogm::DogmParams params;
  rdogm::dogm::ObjectParams object_params;
  try {
    object_params = rdogm::dogm::ObjectParams::fromYamlFile(objects_config);
    params = rdogm::dogm::DogmParams::fromYamlFile(config);
    if (!mode.empty()) {
      // --mode sets every switch to its preset: an ablation written in the config would be lost.
      const std::string w = params.modeResetWarning("dogm_node", mode);
      if (!w.empty()) std::fprintf(stderr, "%s\n", w.c_str());
      params.applyMode(mode == "hsbof_rs" ? rdogm::dogm::Mode::kHsbofRs
                                          : rdogm::dogm::Mode::kRadarCentric);
    }
    if (threads) params.compute.threads = *threads;
    params.validate();
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  TimingLog timing;
  if (!timing_csv.empty() && !timing.open(timing_csv)) {
    return fail("--timing-csv: cannot write '" + timing_csv + "'");
  }

  rdogm::dds::installShutdownHandlers();
  try {
    rdogm::dds::ParticipantOptions popts;
    popts.domain_id = rdogm::dds::resolveDomainId(domain);
    popts.name = "dogm_node";
    popts.profiles_file = profiles;
    popts.security_dir = secure_dir;
    rdogm::dds::Participant participant(popts);
    namespace topics = rdogm::dds::topics;
    // Polled, not a listener: the main thread takes a scan only when it is ready for it, so a
    // slow cycle slows the bridge (bounded KEEP_ALL) instead of losing scans.
    rdogm::dds::Reader<rdogm_msgs::msg::RadarScanPubSubType> scan_reader(
        participant, topics::kRadarScan, topics::radarScanLosslessQos());
    rdogm::dds::Writer<rdogm_msgs::msg::DynamicGridPubSubType> grid_writer(
        participant, topics::kGrid, topics::gridWriterQos());
    std::optional<rdogm::dds::Writer<nav_msgs::msg::OccupancyGridPubSubType>> occupancy_writer;
    if (!no_occupancy) {
      occupancy_writer.emplace(participant, topics::kOccupancy, topics::occupancyQos());
    }
    rdogm::dds::Writer<rdogm_msgs::msg::DynamicObjectArrayPubSubType> objects_writer(
        participant, topics::kObjects, topics::objectsLosslessQos());
    rdogm::dds::Writer<visualization_msgs::msg::MarkerArrayPubSubType> markers_writer(
        participant, topics::kMarkers, topics::markersQos());

    rdogm::dogm::DogmFilter filter(params, seed);
    rdogm::dogm::ObjectExtractor extractor(object_params);
    std::fprintf(stderr, "dogm_node: mode %s, grid %d x %d at %.2f m, domain %d\n",
                 rdogm::dogm::modeName(params.mode), params.gridCells(), params.gridCells(),
                 params.grid.resolution_m, popts.domain_id);

    rdogm_msgs::msg::RadarScan scan_msg;
    rdogm::RadarScanData scan;
    rdogm::GridSnapshot snapshot;
    rdogm_msgs::msg::DynamicGrid grid_msg;
    nav_msgs::msg::OccupancyGrid occupancy_msg;
    Stats period, total;
    // The extraction worker: finish() on the gathered state, objects + markers out, its part of
    // the timing row. Only it touches the extractor's tracks and the two writers.
    std::mutex worker_stats_mutex;
    WorkerStats worker_period;
    // Samples given up at shutdown because a matched reader stopped acknowledging (writeLossless).
    LosslessWrites grid_writes, objects_writes;
    rdogm_msgs::msg::DynamicObjectArray objects_msg;
    visualization_msgs::msg::MarkerArray markers_msg;
    auto extractAndPublish = [&](ExtractionJob& job) {
      bool timed = false;
      try {
        if (job.reset_before) extractor.reset();
        const std::int64_t stamp_us = job.input.timestamp_us;
        const auto t_start = Clock::now();
        const auto& objects = extractor.finish(job.input);
        const auto t_extracted = Clock::now();
        rdogm::convert::toMsg(objects, stamp_us, objects_msg);
        writeLossless(objects_writer, objects_msg, objects_writes);
        rdogm::convert::toMarkers(objects, stamp_us, markers_msg);
        markers_writer.write(markers_msg);
        const auto t_published = Clock::now();
        timing.workerDone(job.timing_seq, steadyNs(t_extracted), steadyNs(t_published));
        timed = true;
        std::lock_guard<std::mutex> lock(worker_stats_mutex);
        ++worker_period.frames;
        worker_period.objects += objects.size();
        worker_period.extract_ms.push_back(
            std::chrono::duration<double, std::milli>(t_extracted - t_start).count());
        worker_period.publish_ms.push_back(
            std::chrono::duration<double, std::milli>(t_published - t_extracted).count());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dogm_node: object extraction failed: %s\n", e.what());
        if (!timed) timing.workerDone(job.timing_seq, 0, 0);  // the later rows still go out
        rdogm::dds::requestShutdown();
      }
    };
    // Two slots: one being extracted, one waiting, while the main thread updates the next scan.
    constexpr std::size_t kExtractionQueue = 2;
    static_assert(kExtractionQueue + 1 < TimingLog::kRing, "timing rows would be overwritten");
    ExtractionWorker worker(kExtractionQueue, extractAndPublish);
    bool reset_pending = false;  // the next job forgets the tracks first
    auto next_log = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(log_period_s));
    auto next_occupancy = Clock::now();
    const auto occupancy_period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(occupancy_rate_hz > 0 ? 1.0 / occupancy_rate_hz : 0.0));
    bool occupancy_pending = false;
    // The occupancy view of the current snapshot, when its period has passed.
    auto publishOccupancyIfDue = [&](Clock::time_point now) {
      if (!occupancy_writer || !occupancy_pending || now < next_occupancy) return;
      rdogm::convert::toOccupancyGrid(snapshot, occupancy_msg);
      occupancy_writer->write(occupancy_msg);
      if (timing.enabled()) timing.current().occupancy_written = steadyNs(Clock::now());
      occupancy_pending = false;
      next_occupancy = now + occupancy_period;
    };

    // One scan: convert, update, publish the grid (or count why it was not used).
    auto processScan = [&](Clock::time_point taken) {
      if (timing.enabled()) timing.begin(taken);
      const std::string problem = rdogm::convert::fromMsg(scan_msg, scan);
      if (!problem.empty()) {
        ++period.invalid_msgs;
        ++total.invalid_msgs;
        if (period.invalid_msgs == 1) {  // once per log period
          std::fprintf(stderr, "dogm_node: scan refused (sensor %u): %s\n", scan_msg.sensor_id(),
                       problem.c_str());
        }
        return;
      }
      const auto t0 = Clock::now();
      ScanTiming& tm = timing.current();
      tm.converted = steadyNs(t0);
      const rdogm::dogm::UpdateResult r = filter.update(scan);
      if (timing.enabled()) {
        tm.stamp_us = scan.timestamp_us;
        tm.detections = scan.detections.size();
        tm.updated = steadyNs(Clock::now());
      }
      ++period.scans;
      period.rejected_detections += r.detections_rejected;
      period.decimated_detections += r.detections_decimated;
      if (r.status == rdogm::dogm::UpdateStatus::kSkippedTimeBackwards ||
          r.status == rdogm::dogm::UpdateStatus::kSkippedInvalid) {
        ++period.skipped_backwards;
        if (period.skipped_backwards == 1) {  // once per log period
          std::fprintf(stderr, "dogm_node: scan skipped: %s\n", r.message.c_str());
        }
        return;
      }
      if (r.status == rdogm::dogm::UpdateStatus::kResetTimeJump) {
        ++period.resets;
        reset_pending = true;  // the worker resets the extractor in scan order
        std::fprintf(stderr, "dogm_node: %s\n", r.message.c_str());
      }
      const auto t_updated = Clock::now();
      // The grid goes out first: its readers need nothing from the object extraction, which
      // would otherwise add its time (HDBSCAN over the particles) to every grid's latency.
      filter.snapshot(snapshot);
      if (timing.enabled()) {
        tm.particles = filter.numParticles();
        tm.snapshot = steadyNs(Clock::now());
      }
      rdogm::convert::toMsg(snapshot, grid_msg);
      if (timing.enabled()) tm.grid_msg = steadyNs(Clock::now());
      // A bounded KEEP_ALL writer blocks while a lossless reader is behind: wait for it.
      const bool grid_delivered = writeLossless(grid_writer, grid_msg, grid_writes);
      const auto t_grid_written = Clock::now();
      if (timing.enabled()) tm.grid_written = steadyNs(t_grid_written);
      // The occupancy view is a view of the same grid: out before the objects as well.
      occupancy_pending = true;
      publishOccupancyIfDue(t_grid_written);
      // The objects of the same time, from the worker; consumers pair them with the grid by
      // timestamp (the two topics may arrive in either order). The filter state must not change
      // before the gather: it is done here, before the next update.
      bool waited = false;
      ExtractionJob& job = worker.acquire(waited);
      if (waited) ++period.extraction_waits;
      extractor.gather(filter, scan.timestamp_us, job.input);
      job.reset_before = reset_pending;
      reset_pending = false;
      job.timing_seq = timing.currentSeq();
      timing.expectWorker();
      worker.submit();
      const auto t_handed = Clock::now();
      period.cycle_ms.push_back(std::chrono::duration<double, std::milli>(t_updated - t0).count());
      period.publish_ms.push_back(
          std::chrono::duration<double, std::milli>(t_handed - t_updated).count());
      if (grid_delivered) ++period.grids;
    };

    while (!rdogm::dds::shutdownRequested()) {
      if (scan_reader.takeWait(scan_msg, std::chrono::milliseconds(50))) {
        processScan(Clock::now());
      }
      const auto now = Clock::now();
      publishOccupancyIfDue(now);
      if (now >= next_log) {
        WorkerStats w;
        {
          std::lock_guard<std::mutex> lock(worker_stats_mutex);
          std::swap(w, worker_period);
        }
        // cycle = filter update (main thread); extraction and the objects' publication run on
        // the worker; waits = scans whose hand-off waited for the worker.
        std::fprintf(
            stderr,
            "dogm_node: %.1f scans/s, cycle median %.2f ms, publish median %.2f ms, "
            "extraction median %.2f ms, objects publish median %.2f ms, "
            "extraction waits %llu, particles %zu, objects %.1f, "
            "grids %llu, "
            "skipped %llu, resets %llu, refused msgs %llu, non-finite detections %llu, "
            "decimated %llu\n",
            static_cast<double>(period.scans) / log_period_s, median(period.cycle_ms),
            median(period.publish_ms), median(w.extract_ms), median(w.publish_ms),
            static_cast<unsigned long long>(period.extraction_waits), filter.numParticles(),
            w.frames ? static_cast<double>(w.objects) / static_cast<double>(w.frames) : 0.0,
            static_cast<unsigned long long>(period.grids),
            static_cast<unsigned long long>(period.skipped_backwards),
            static_cast<unsigned long long>(period.resets),
            static_cast<unsigned long long>(period.invalid_msgs),
            static_cast<unsigned long long>(period.rejected_detections),
            static_cast<unsigned long long>(period.decimated_detections));
        total.scans += period.scans;
        total.grids += period.grids;
        total.extraction_waits += period.extraction_waits;
        period = Stats{};
        next_log = now + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(log_period_s));
      }
    }
    // Stopping: the scans already received are still processed (the bridge counts them as
    // delivered), then the last occupancy view is published.
    while (scan_reader.take(scan_msg)) {
      processScan(Clock::now());
    }
    if (occupancy_writer && occupancy_pending) {
      rdogm::convert::toOccupancyGrid(snapshot, occupancy_msg);
      occupancy_writer->write(occupancy_msg);
    }
    timing.flush();
    worker.stop();  // the queued scans' objects go out, in order
    // (a writer that gave a sample up will not get its acknowledgements either)
    if (!grid_writes.wedged.load()) grid_writer.waitForAcknowledgments(std::chrono::seconds(5));
    if (!objects_writes.wedged.load()) {
      objects_writer.waitForAcknowledgments(std::chrono::seconds(5));
    }
    total.scans += period.scans;
    total.grids += period.grids;
    total.extraction_waits += period.extraction_waits;
    std::fprintf(stderr,
                 "dogm_node: stopped: %llu scans, %llu grids, extraction waits %llu, given up at "
                 "shutdown %llu grids, %llu objects\n",
                 static_cast<unsigned long long>(total.scans),
                 static_cast<unsigned long long>(total.grids),
                 static_cast<unsigned long long>(total.extraction_waits),
                 static_cast<unsigned long long>(grid_writes.given_up.load()),
                 static_cast<unsigned long long>(objects_writes.given_up.load()));
    return 0;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
