// dogm_node's --timing-csv: the steady-clock (CLOCK_MONOTONIC, shared by every process of the
// host) time of each stage of every processed scan, one CSV row per scan, for dogm_wire_bench
// (docs/performance.md). Stage order: taken, converted, updated, snapshot, grid_msg,
// grid_written, [occupancy_written when due], extracted, objects_written.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace rdogm::node {

using Clock = std::chrono::steady_clock;

inline std::int64_t steadyNs(Clock::time_point t) {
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
  /// More rows than are open at once: rows stay open from the oldest scan whose objects are
  /// still being extracted to the current scan, i.e. (hand-off queue slots + 1) × the scans per
  /// published state (about 5 for five radars at 98 scans/s and a 20 Hz grid). A row still open
  /// when the ring is full goes out as it is.
  static constexpr std::size_t kRing = 256;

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

}  // namespace rdogm::node
