// When dogm_node publishes a state: at most `rate_hz` times per second of scan time. Scan time
// (the scans' timestamps), not the wall clock, so a replay at any speed publishes the same states
// and a reader can tell from the stamps which ones to expect. Pure core: no middleware.
#pragma once

#include <cstdint>

namespace rdogm::dogm {

class OutputSchedule {
 public:
  /// rate_hz <= 0: every state is due.
  explicit OutputSchedule(double rate_hz);

  /// Whether the state after the update at stamp_us is published. The first state is, and so is
  /// the first after `restart` (a filter reset). Then states are due on a grid of one period
  /// anchored at the first published stamp: the first state at or after each due time, so the
  /// published rate is the scan rate's when that is lower, and `rate_hz` on average otherwise. A
  /// gap longer than a period re-anchors the grid at the scan after it. A stamp before the last
  /// due one (the filter skips those) is not due.
  bool due(std::int64_t stamp_us, bool restart = false);

  std::int64_t periodUs() const { return period_us_; }

 private:
  std::int64_t period_us_ = 0;
  bool started_ = false;
  std::int64_t next_us_ = 0;
};

}  // namespace rdogm::dogm
