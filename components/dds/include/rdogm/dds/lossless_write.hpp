// The one lossless-write policy of the project's reliable KEEP_ALL writers (rt/radar/scan,
// rt/dogm/grid, rt/dogm/objects): a write that blocks because a matched reader is behind is
// retried until that reader catches up, so nothing is dropped for a slow reader. Used by
// dogm_bridge (dataset replay and ROS 2 input), dogm_node and dogm_wire_bench.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>

#include "rdogm/dds/shutdown.hpp"

namespace rdogm::dds {

/// How a writer behaves while a write blocks.
struct LosslessPolicy {
  std::string who;  ///< program name, the prefix of the report line ("dogm_node")
  /// A write blocked this long is reported, and again every such period (0: never reported).
  std::chrono::milliseconds report_every{5000};
  /// After a shutdown request a blocked sample is retried this much longer, then given up (so a
  /// reader that stopped acknowledging cannot keep the program from stopping). 0: at once.
  std::chrono::milliseconds shutdown_grace{0};
};

/// What one lossless write did.
enum class WriteOutcome {
  kWritten,    ///< delivered to the writer's history
  kNoReaders,  ///< blocked, and then no reader was left to deliver to
  kGivenUp,    ///< blocked past a shutdown request (and its grace): the sample is given up
};

/// Per-writer state of the policy, kept by one thread.
class LosslessWriteState {
 public:
  explicit LosslessWriteState(LosslessPolicy policy) : policy_(std::move(policy)) {}
  const LosslessPolicy& policy() const { return policy_; }
  std::uint64_t givenUp() const { return given_up_; }
  /// A sample was given up: the readers will not acknowledge the writer's history either.
  bool wedged() const { return wedged_; }

  /// Writes `msg`, retrying while a matched reader is behind. `what` names the sample in the
  /// report line ("scan 49"; empty: "write on <topic>"). Once a sample was given up at shutdown,
  /// later samples are given up at once (each attempt would block for max_blocking_time).
  template <class W, class M>
  WriteOutcome write(W& writer, const M& msg, const std::string& what = std::string()) {
    using Clock = std::chrono::steady_clock;
    if (wedged_ && writer.matchedReaders() > 0) {
      ++given_up_;
      return WriteOutcome::kGivenUp;
    }
    if (writer.write(msg)) return WriteOutcome::kWritten;
    const auto start = Clock::now();
    auto next_report = start + policy_.report_every;
    for (;;) {
      const int readers = writer.matchedReaders();
      if (readers == 0) return WriteOutcome::kNoReaders;
      const auto now = Clock::now();
      if (shutdownRequested()) {
        if (!shutdown_seen_) shutdown_seen_ = now;
        if (now - *shutdown_seen_ >= policy_.shutdown_grace) {
          ++given_up_;
          wedged_ = true;
          std::fprintf(stderr,
                       "%s: stopping: a sample on %s given up, %d matched readers did not "
                       "acknowledge for %.1f s\n",
                       policy_.who.c_str(), writer.topicName().c_str(), readers,
                       std::chrono::duration<double>(now - start).count());
          return WriteOutcome::kGivenUp;
        }
      }
      if (policy_.report_every.count() > 0 && now >= next_report) {
        const std::string label = what.empty() ? "write on " + writer.topicName() : what;
        std::fprintf(stderr, "%s: %s blocked for %.0f s (%d matched readers)\n",
                     policy_.who.c_str(), label.c_str(),
                     std::chrono::duration<double>(now - start).count(), readers);
        next_report = now + policy_.report_every;
      }
      if (writer.write(msg)) return WriteOutcome::kWritten;
    }
  }

 private:
  LosslessPolicy policy_;
  std::uint64_t given_up_ = 0;
  bool wedged_ = false;
  std::optional<std::chrono::steady_clock::time_point> shutdown_seen_;
};

}  // namespace rdogm::dds
