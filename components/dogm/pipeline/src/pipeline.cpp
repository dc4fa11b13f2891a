#include "rdogm/dogm/pipeline.hpp"

#include <chrono>

namespace rdogm::dogm {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

Pipeline::Pipeline(const DogmParams& params, const ObjectParams& object_params, std::uint64_t seed)
    : filter_(params, seed), extractor_(object_params) {}

const ScanOutcome& Pipeline::update(const RadarScanData& scan) {
  const auto t0 = Clock::now();
  outcome_.update = filter_.update(scan);
  outcome_.update_ms = msSince(t0);
  const UpdateStatus s = outcome_.update.status;
  outcome_.extract = s != UpdateStatus::kSkippedTimeBackwards && s != UpdateStatus::kSkippedInvalid;
  // The filter forgot everything before this scan; tracks that outlived it would pair the new
  // state's clusters with objects of another time.
  outcome_.tracks_reset = s == UpdateStatus::kResetTimeJump;
  if (outcome_.tracks_reset) reset_pending_ = true;
  if (outcome_.extract) last_timestamp_us_ = scan.timestamp_us;
  return outcome_;
}

void Pipeline::gather(ExtractionJob& job) {
  extractor_.gather(filter_, last_timestamp_us_, job.input);
  job.reset_tracks = reset_pending_;
  reset_pending_ = false;
}

const std::vector<ObjectState>& Pipeline::finish(const ExtractionJob& job) {
  const auto t0 = Clock::now();
  if (job.reset_tracks) extractor_.reset();
  const std::vector<ObjectState>& objects = extractor_.finish(job.input);
  extract_ms_ = msSince(t0);
  return objects;
}

const ScanOutcome& Pipeline::process(const RadarScanData& scan) {
  update(scan);
  if (outcome_.extract) {
    gather(job_);
    finish(job_);
  }
  return outcome_;
}

}  // namespace rdogm::dogm
