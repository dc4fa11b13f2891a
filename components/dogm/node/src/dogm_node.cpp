#include "dogm_node.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>

#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/shutdown.hpp"
#include "rdogm/dds/topics.hpp"

namespace rdogm::node {

namespace {

namespace topics = dds::topics;

/// Two slots: one being extracted, one waiting, while the main thread updates the next scan.
constexpr std::size_t kExtractionQueue = 2;
static_assert(kExtractionQueue + 1 < TimingLog::kRing, "timing rows would be overwritten");

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double msBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

dogm::DogmParams loadParams(const DogmNodeOptions& o) {
  dogm::DogmParams p = dogm::DogmParams::fromYamlFile(o.config);
  if (!o.mode.empty()) {
    // --mode sets every switch to its preset: an ablation written in the config would be lost.
    const std::string w = p.modeResetWarning("dogm_node", o.mode);
    if (!w.empty()) std::fprintf(stderr, "%s\n", w.c_str());
    p.applyMode(o.mode == "hsbof_rs" ? dogm::Mode::kHsbofRs : dogm::Mode::kRadarCentric);
  }
  if (o.threads) p.compute.threads = *o.threads;
  if (o.grid_rate_hz) p.output.grid_rate_hz = *o.grid_rate_hz;
  if (o.occupancy_rate_hz) p.output.occupancy_rate_hz = *o.occupancy_rate_hz;
  if (o.objects) {
    p.output.objects = *o.objects == "every_scan" ? dogm::ObjectsCadence::kEveryScan
                                                  : dogm::ObjectsCadence::kWithGrid;
  }
  p.validate();
  return p;
}

/// A lossless grid or objects sample: 5 s more after a shutdown request, then given up.
dds::LosslessPolicy nodePolicy() {
  dds::LosslessPolicy p;
  p.who = "dogm_node";
  p.shutdown_grace = std::chrono::seconds(5);
  return p;
}

}  // namespace

DogmNode::DogmNode(const DogmNodeOptions& options)
    : opt_(options),
      params_(loadParams(options)),
      object_params_(dogm::ObjectParams::fromYamlFile(options.objects_config)),
      grid_writes_(nodePolicy()),
      grid_schedule_(params_.output.grid_rate_hz),
      occupancy_schedule_(params_.output.occupancy_rate_hz),
      objects_writes_(nodePolicy()) {
  if (!opt_.timing_csv.empty() && !timing_.open(opt_.timing_csv)) {
    throw std::runtime_error("--timing-csv: cannot write '" + opt_.timing_csv + "'");
  }
  dds::ParticipantOptions popts;
  popts.domain_id = dds::resolveDomainId(opt_.domain);
  popts.name = "dogm_node";
  popts.profiles_file = opt_.profiles;
  popts.security_dir = opt_.secure_dir;
  participant_ = std::make_unique<dds::Participant>(popts);
  // Polled, not a listener: a scan is taken only when the node is ready for it, so a slow cycle
  // slows the bridge (bounded KEEP_ALL) instead of losing scans.
  scan_reader_.emplace(*participant_, topics::kRadarScan, topics::radarScanLosslessQos());
  grid_writer_.emplace(*participant_, topics::kGrid, topics::gridWriterQos());
  if (!opt_.no_occupancy) {
    occupancy_writer_.emplace(*participant_, topics::kOccupancy, topics::occupancyQos());
  }
  objects_writer_.emplace(*participant_, topics::kObjects, topics::objectsLosslessQos());
  markers_writer_.emplace(*participant_, topics::kMarkers, topics::markersQos());
  pipeline_ = std::make_unique<dogm::Pipeline>(params_, object_params_, opt_.seed);

  log_period_ = seconds(opt_.log_period_s);
  next_log_ = Clock::now() + log_period_;
  worker_ = std::make_unique<OrderedWorker<Job>>(kExtractionQueue,
                                                 [this](Job& job) { extractAndPublish(job); });
  const auto rate = [](double hz) {
    if (hz <= 0) return std::string("every update");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g Hz", hz);
    return std::string(buf);
  };
  std::fprintf(stderr,
               "dogm_node: mode %s, grid %d x %d at %.2f m, domain %d, output: grid %s, objects "
               "%s, occupancy %s\n",
               dogm::modeName(params_.mode), params_.gridCells(), params_.gridCells(),
               params_.grid.resolution_m, popts.domain_id,
               rate(params_.output.grid_rate_hz).c_str(),
               dogm::objectsCadenceName(params_.output.objects),
               opt_.no_occupancy ? "off" : rate(params_.output.occupancy_rate_hz).c_str());
}

DogmNode::~DogmNode() {
  if (worker_) worker_->stop();
}

// The worker: the objects of a gathered state, objects + markers out, its part of the timing
// row. Only it touches the pipeline's tracks and these two writers.
void DogmNode::extractAndPublish(Job& job) {
  bool timed = false;
  try {
    const std::int64_t stamp_us = job.extraction.input.timestamp_us;
    const auto t_start = Clock::now();
    const auto& objects = pipeline_->finish(job.extraction);
    const auto t_extracted = Clock::now();
    convert::toMsg(objects, stamp_us, objects_msg_);
    objects_writes_.write(*objects_writer_, objects_msg_);
    convert::toMarkers(objects, stamp_us, markers_msg_);
    markers_writer_->write(markers_msg_);
    const auto t_published = Clock::now();
    if (job.timed) timing_.workerDone(job.timing_seq, steadyNs(t_extracted), steadyNs(t_published));
    timed = true;
    std::lock_guard<std::mutex> lock(worker_stats_mutex_);
    ++worker_period_.frames;
    worker_period_.objects += objects.size();
    worker_period_.extract_ms.push_back(msBetween(t_start, t_extracted));
    worker_period_.publish_ms.push_back(msBetween(t_extracted, t_published));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dogm_node: object extraction failed: %s\n", e.what());
    if (!timed && job.timed)
      timing_.workerDone(job.timing_seq, 0, 0);  // the later rows still go out
    dds::requestShutdown();
  }
}

void DogmNode::publishGrid(bool view_now, bool timed) {
  ScanTiming scratch;
  ScanTiming& tm = timed ? timing_.current() : scratch;
  pipeline_->filter().snapshot(snapshot_);
  if (timing_.enabled()) {
    tm.particles = pipeline_->filter().numParticles();
    tm.snapshot = steadyNs(Clock::now());
  }
  convert::toMsg(snapshot_, grid_msg_);
  if (timing_.enabled()) tm.grid_msg = steadyNs(Clock::now());
  const bool delivered =
      grid_writes_.write(*grid_writer_, grid_msg_) != dds::WriteOutcome::kGivenUp;
  if (timing_.enabled()) tm.grid_written = steadyNs(Clock::now());
  grid_behind_ = false;
  view_behind_ = true;
  // The occupancy view is a view of the same grid: out before the objects as well.
  if (occupancy_writer_ && (occupancy_schedule_.due(state_stamp_us_) || view_now)) {
    publishView();
    if (timing_.enabled()) tm.occupancy_written = steadyNs(Clock::now());
  }
  if (delivered) ++period_.grids;
}

void DogmNode::publishView() {
  convert::toOccupancyGrid(snapshot_, occupancy_msg_);
  occupancy_writer_->write(occupancy_msg_);
  view_behind_ = false;
}

void DogmNode::handOffObjects(bool timed) {
  // The objects of the same time, from the worker; consumers pair them with the grid by
  // timestamp (the two topics may arrive in either order). The gather must come before the next
  // update.
  bool waited = false;
  Job& job = worker_->acquire(waited);
  if (waited) ++period_.extraction_waits;
  pipeline_->gather(job.extraction);
  job.timed = timed && timing_.enabled();
  if (job.timed) {
    job.timing_seq = timing_.currentSeq();
    timing_.expectWorker();
  }
  worker_->submit();
  objects_behind_ = false;
}

// One scan: convert, update, publish the grid, hand the extraction over (or count why the scan
// was not used).
void DogmNode::onScan(Clock::time_point taken) {
  if (timing_.enabled()) timing_.begin(taken);
  const std::string problem = convert::fromMsg(scan_msg_, scan_);
  if (!problem.empty()) {
    ++period_.invalid_msgs;
    ++total_.invalid_msgs;
    if (period_.invalid_msgs == 1) {  // once per log period
      std::fprintf(stderr, "dogm_node: scan refused (sensor %u): %s\n", scan_msg_.sensor_id(),
                   problem.c_str());
    }
    return;
  }
  const auto t0 = Clock::now();
  ScanTiming& tm = timing_.current();
  tm.converted = steadyNs(t0);
  const dogm::ScanOutcome& r = pipeline_->update(scan_);
  const auto t_updated = Clock::now();
  if (timing_.enabled()) {
    tm.stamp_us = scan_.timestamp_us;
    tm.detections = scan_.detections.size();
    tm.updated = steadyNs(t_updated);
  }
  ++period_.scans;
  period_.rejected_detections += r.update.detections_rejected;
  period_.decimated_detections += r.update.detections_decimated;
  period_.multipath_detections += r.update.detections_multipath;
  if (!r.extract) {
    ++period_.skipped;
    if (period_.skipped == 1) {  // once per log period
      std::fprintf(stderr, "dogm_node: scan skipped: %s\n", r.update.message.c_str());
    }
    return;
  }
  if (r.tracks_reset) {
    ++period_.resets;
    std::fprintf(stderr, "dogm_node: %s\n", r.update.message.c_str());
  }
  state_stamp_us_ = scan_.timestamp_us;
  // The grid goes out first: its readers need nothing from the object extraction, which would
  // otherwise add its time (HDBSCAN* over the particles) to every grid's latency.
  const bool grid_due = grid_schedule_.due(scan_.timestamp_us, r.tracks_reset);
  if (grid_due) {
    publishGrid(false, true);
  } else {
    grid_behind_ = true;
  }
  if (grid_due || params_.output.objects == dogm::ObjectsCadence::kEveryScan) {
    handOffObjects(true);
  } else {
    objects_behind_ = true;
  }
  period_.cycle_ms.push_back(msBetween(t0, t_updated));
  period_.publish_ms.push_back(msBetween(t_updated, Clock::now()));
}

void DogmNode::logStatus() {
  WorkerStats w;
  {
    std::lock_guard<std::mutex> lock(worker_stats_mutex_);
    std::swap(w, worker_period_);
  }
  // cycle = filter update (main thread); extraction and the objects' publication run on the
  // worker; waits = scans whose hand-off waited for the worker.
  std::fprintf(stderr,
               "dogm_node: %.1f scans/s, cycle median %.2f ms, publish median %.2f ms, "
               "extraction median %.2f ms, objects publish median %.2f ms, "
               "extraction waits %llu, particles %zu, objects %.1f, grids %llu, "
               "skipped %llu, resets %llu, refused msgs %llu, non-finite detections %llu, "
               "decimated %llu, multipath %llu\n",
               static_cast<double>(period_.scans) / opt_.log_period_s, median(period_.cycle_ms),
               median(period_.publish_ms), median(w.extract_ms), median(w.publish_ms),
               static_cast<unsigned long long>(period_.extraction_waits),
               pipeline_->filter().numParticles(),
               w.frames ? static_cast<double>(w.objects) / static_cast<double>(w.frames) : 0.0,
               static_cast<unsigned long long>(period_.grids),
               static_cast<unsigned long long>(period_.skipped),
               static_cast<unsigned long long>(period_.resets),
               static_cast<unsigned long long>(period_.invalid_msgs),
               static_cast<unsigned long long>(period_.rejected_detections),
               static_cast<unsigned long long>(period_.decimated_detections),
               static_cast<unsigned long long>(period_.multipath_detections));
  total_.scans += period_.scans;
  total_.grids += period_.grids;
  total_.extraction_waits += period_.extraction_waits;
  period_ = Stats{};
}

void DogmNode::spin() {
  while (!dds::shutdownRequested()) {
    if (scan_reader_->takeWait(scan_msg_, std::chrono::milliseconds(50))) onScan(Clock::now());
    const auto now = Clock::now();
    if (now >= next_log_) {
      logStatus();
      next_log_ = now + log_period_;
    }
  }
  // Stopping: the scans already received are still processed (the bridge counts them as
  // delivered), then the last state goes out where the schedule had not published it: grid,
  // objects, occupancy view.
  while (scan_reader_->take(scan_msg_)) onScan(Clock::now());
  if (grid_behind_) {
    publishGrid(true, false);  // not a scan's row of the timing log
    if (objects_behind_) handOffObjects(false);
  } else if (occupancy_writer_ && view_behind_) {
    publishView();
  }
  timing_.flush();
  worker_->stop();  // the queued scans' objects go out, in order
  // (a writer that gave a sample up will not get its acknowledgements either)
  if (!grid_writes_.wedged()) grid_writer_->waitForAcknowledgments(std::chrono::seconds(5));
  if (!objects_writes_.wedged()) objects_writer_->waitForAcknowledgments(std::chrono::seconds(5));
  // The last view, for readers that are there now (late joiners get it while the node lives).
  if (occupancy_writer_) occupancy_writer_->waitForAcknowledgments(std::chrono::seconds(2));
  total_.scans += period_.scans;
  total_.grids += period_.grids;
  total_.extraction_waits += period_.extraction_waits;
  std::fprintf(stderr,
               "dogm_node: stopped: %llu scans, %llu grids, extraction waits %llu, given up at "
               "shutdown %llu grids, %llu objects\n",
               static_cast<unsigned long long>(total_.scans),
               static_cast<unsigned long long>(total_.grids),
               static_cast<unsigned long long>(total_.extraction_waits),
               static_cast<unsigned long long>(grid_writes_.givenUp()),
               static_cast<unsigned long long>(objects_writes_.givenUp()));
}

}  // namespace rdogm::node
