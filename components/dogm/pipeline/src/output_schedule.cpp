#include "rdogm/dogm/output_schedule.hpp"

#include <cmath>

namespace rdogm::dogm {

OutputSchedule::OutputSchedule(double rate_hz)
    : period_us_(rate_hz > 0.0 ? static_cast<std::int64_t>(std::llround(1e6 / rate_hz)) : 0) {}

bool OutputSchedule::due(std::int64_t stamp_us, bool restart) {
  if (period_us_ <= 0) return true;
  if (started_ && !restart && stamp_us < next_us_) return false;
  // Next due time: one period after the last one; after a gap longer than that, one period
  // after this scan.
  next_us_ = (started_ && !restart && stamp_us < next_us_ + period_us_) ? next_us_ + period_us_
                                                                          : stamp_us + period_us_;
  started_ = true;
  return true;
}

}  // namespace rdogm::dogm
