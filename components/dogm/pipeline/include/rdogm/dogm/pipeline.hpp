// The one road from a radar scan to objects: the DOGM filter, the object extraction and what a
// filter reset means for the tracks. dogm_node, dogm_eval and dogm_bench all run this type, so the
// objects of a scan sequence are the same wherever it is processed. Pure core: no middleware.
#pragma once

#include <cstdint>
#include <vector>

#include "rdogm/common/types.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/dogm/object_extractor.hpp"
#include "rdogm/dogm/object_params.hpp"
#include "rdogm/dogm/params.hpp"

namespace rdogm::dogm {

/// What one scan did to the filter.
struct ScanOutcome {
  UpdateResult update;        ///< the filter's result (status, counters, step times)
  bool extract = false;       ///< the filter state changed: objects follow for this scan
  bool tracks_reset = false;  ///< the filter was reset (time jump): the tracks start again
  double update_ms = 0.0;     ///< wall time of the filter update
};

/// What the object extraction of one scan needs, taken from the filter right after its update
/// (Pipeline::gather), so that Pipeline::finish can run on another thread while the filter goes
/// on with the next scan. Reuse one job across scans: it keeps its capacity.
struct ExtractionJob {
  ExtractionInput input;
  bool reset_tracks = false;  ///< forget every track before this extraction (a filter reset)
};

class Pipeline {
 public:
  /// Throws ConfigError when either parameter set does not validate.
  Pipeline(const DogmParams& params, const ObjectParams& object_params, std::uint64_t seed = 1);

  /// One scan, synchronously: filter update, then (when the state changed) the objects of the
  /// new state. A skipped scan (time backwards, unusable pose) changes nothing: objects() stays
  /// what it was. Equivalent to update() + gather() + finish().
  const ScanOutcome& process(const RadarScanData& scan);

  /// The two halves of process() for a caller that extracts on another thread: update() runs the
  /// filter; when its outcome says `extract`, gather() must follow before the next update(), and
  /// finish() of the jobs in scan order gives exactly the objects of process().
  const ScanOutcome& update(const RadarScanData& scan);
  void gather(ExtractionJob& job);
  /// Objects of a gathered job; touches only the extractor (tracks), never the filter.
  const std::vector<ObjectState>& finish(const ExtractionJob& job);

  /// Objects of the last finish() / process().
  const std::vector<ObjectState>& objects() const { return extractor_.objects(); }
  /// Wall time of the last finish(), milliseconds.
  double lastExtractMs() const { return extract_ms_; }
  const ScanOutcome& lastOutcome() const { return outcome_; }

  const DogmFilter& filter() const { return filter_; }
  DogmFilter& filter() { return filter_; }
  const ObjectExtractor& extractor() const { return extractor_; }
  const DogmParams& params() const { return filter_.params(); }

 private:
  DogmFilter filter_;
  ObjectExtractor extractor_;
  ScanOutcome outcome_;
  ExtractionJob job_;           ///< of process()
  bool reset_pending_ = false;  ///< a reset not yet handed to an extraction
  std::int64_t last_timestamp_us_ = 0;
  double extract_ms_ = 0.0;
};

}  // namespace rdogm::dogm
