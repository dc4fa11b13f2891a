// static_map_exporter: the thin DDS node around StaticMapBuilder. It reads parameters, wires
// rt/dogm/grid → a bounded queue → an integration thread, and on a timer publishes
// rt/static_map/octomap (on change), writes FILE.bt (atomically) and logs one status line.
//
// Threads: the DDS listener only copies the message into the queue (the oldest is dropped when
// full); the worker converts and integrates; the main thread serialises under the map's lock and
// writes/publishes outside it.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/shutdown.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/static_map/atomic_file.hpp"
#include "rdogm/static_map/static_map_builder.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"

namespace {

using Clock = std::chrono::steady_clock;
using GridMsg = rdogm_msgs::msg::DynamicGrid;
constexpr const char* kName = "static_map_exporter";
constexpr double kBytesPerMb = 1024.0 * 1024.0;
constexpr auto kPollPeriod = std::chrono::milliseconds(20);
constexpr auto kAckTimeout = std::chrono::seconds(2);

/// Latest grids from the listener thread, bounded: the oldest is dropped when full.
class GridQueue {
 public:
  explicit GridQueue(std::size_t depth) : depth_(depth) {}
  void push(const GridMsg& m) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.size() >= depth_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(m);
    }
    cv_.notify_one();
  }
  /// Waits up to `timeout`; false when nothing came (or the queue was closed and is empty).
  bool pop(GridMsg& out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return !queue_.empty() || closed_; });
    if (queue_.empty()) return false;
    out = std::move(queue_.front());
    queue_.pop_front();
    return true;
  }
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  bool closedAndEmpty() {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_ && queue_.empty();
  }
  std::uint64_t dropped() {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  std::size_t depth_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<GridMsg> queue_;
  bool closed_ = false;
  std::uint64_t dropped_ = 0;
};

struct Options {
  std::string out;
  std::optional<double> resolution_m;
  double save_period_s = 5.0;
  std::string config = std::string(RDOGM_CONFIG_DIR) + "/static_map.yaml";
  std::optional<int> domain;
  std::string profiles;
  std::string secure;
};

bool fileExists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

int fail(const std::string& line) {
  std::cerr << kName << ": " << line << std::endl;
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  rdogm::dds::installShutdownHandlers();

  Options opt;
  CLI::App app{
      "Accumulates the static cells of rt/dogm/grid into an OctoMap in the world frame; "
      "writes FILE.bt (atomically) and publishes rt/static_map/octomap.",
      kName};
  app.add_option("--out", opt.out, "OctoMap binary file to write (and continue, if it exists)")
      ->required();
  app.add_option("--resolution", opt.resolution_m, "voxel side in m (default: from --config)");
  app.add_option("--save-period", opt.save_period_s, "seconds between saves of FILE.bt")
      ->capture_default_str();
  app.add_option("--config", opt.config, "YAML parameters")->capture_default_str();
  app.add_option("--domain", opt.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  app.add_option("--profiles", opt.profiles, "Fast DDS XML profiles file");
  app.add_option("--secure", opt.secure, rdogm::dds::kSecureOptionHelp);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    return fail(e.what());
  }
  if (opt.resolution_m && !(*opt.resolution_m > 0.0 && std::isfinite(*opt.resolution_m))) {
    return fail("--resolution: must be a positive number of metres");
  }
  if (!(opt.save_period_s > 0.0 && std::isfinite(opt.save_period_s))) {
    return fail("--save-period: must be a positive number of seconds");
  }

  rdogm::static_map::StaticMapParams params;
  try {
    params = rdogm::static_map::StaticMapParams::fromYamlFile(opt.config);
    if (opt.resolution_m) params.map.resolution_m = *opt.resolution_m;
    params.validate();
  } catch (const rdogm::static_map::ConfigError& e) {
    return fail(e.what());
  }
  int domain = 0;
  try {
    domain = rdogm::dds::resolveDomainId(opt.domain);
  } catch (const rdogm::dds::DdsError& e) {
    return fail(e.what());
  }
  if (!opt.profiles.empty() && !fileExists(opt.profiles)) {
    return fail("--profiles: cannot read '" + opt.profiles + "'");
  }
  if (!opt.secure.empty()) {
    try {
      rdogm::dds::securityProperties(opt.secure);
    } catch (const rdogm::dds::DdsError& e) {
      return fail(std::string("--secure: ") + e.what());
    }
  }

  std::unique_ptr<rdogm::static_map::StaticMapBuilder> builder;
  try {
    builder = std::make_unique<rdogm::static_map::StaticMapBuilder>(params);
  } catch (const rdogm::static_map::ConfigError& e) {
    return fail(e.what());
  }
  if (fileExists(opt.out)) {
    const std::string err = builder->loadFile(opt.out);
    if (!err.empty()) return fail("--out: " + err);
    if (opt.resolution_m && builder->resolution() != *opt.resolution_m) {
      return fail("--resolution " + std::to_string(*opt.resolution_m) + " differs from the " +
                  std::to_string(builder->resolution()) + " m of the existing '" + opt.out + "'");
    }
    std::printf("[%s] continuing '%s': %zu nodes at %.3f m\n", kName, opt.out.c_str(),
                builder->nodes(), builder->resolution());
  } else {
    // Fail now, not at the first save, when the folder is not writable (and leave nothing).
    const std::string probe = opt.out + ".tmp";
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return fail("--out: cannot write '" + probe + "': " + std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
  }
  std::fflush(stdout);

  std::mutex map_mutex;  // guards builder
  std::atomic<std::uint64_t> grids_received{0}, grids_integrated{0}, grids_refused{0};
  std::atomic<std::uint64_t> columns_integrated{0};
  std::int64_t last_grid_us = 0;  // guarded by map_mutex
  GridQueue queue(static_cast<std::size_t>(params.node.queue_depth));

  try {
    rdogm::dds::ParticipantOptions po;
    po.domain_id = domain;
    po.name = kName;
    po.profiles_file = opt.profiles;
    po.security_dir = opt.secure;
    rdogm::dds::Participant participant(po);
    rdogm::dds::Writer<octomap_msgs::msg::OctomapPubSubType> writer(
        participant, rdogm::dds::topics::kOctomap, rdogm::dds::topics::octomapQos());

    auto reader = std::make_unique<rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType>>(
        participant, rdogm::dds::topics::kGrid, rdogm::dds::topics::gridReaderAllQos(),
        [&](const GridMsg& m) {
          ++grids_received;
          queue.push(m);
        });

    std::thread worker([&] {
      GridMsg msg;
      rdogm::GridSnapshot snap;
      while (!queue.closedAndEmpty()) {
        if (!queue.pop(msg, std::chrono::milliseconds(100))) continue;
        const std::string err = rdogm::convert::fromMsg(msg, snap);
        rdogm::static_map::IntegrateStats stats;
        std::string ierr = err;
        if (err.empty()) {
          std::lock_guard<std::mutex> lock(map_mutex);
          ierr = builder->integrate(snap, stats);
          if (ierr.empty()) last_grid_us = snap.timestamp_us;
        }
        if (!ierr.empty()) {
          if (grids_refused++ == 0)
            std::fprintf(stderr, "[%s] grid refused: %s\n", kName, ierr.c_str());
          continue;
        }
        ++grids_integrated;
        columns_integrated += stats.columns_updated;
      }
    });

    octomap_msgs::msg::Octomap map_msg;
    map_msg.header().frame_id(rdogm::convert::kWorldFrame);
    map_msg.binary(true);
    map_msg.id("OcTree");
    std::uint64_t published_version = 0, saved_version = builder->version();
    bool published_once = false, saved_once = false;
    std::size_t last_bytes = 0;
    double last_save_s = 0.0;

    auto publish = [&] {
      std::uint64_t version = 0;
      {
        std::lock_guard<std::mutex> lock(map_mutex);
        map_msg.data(builder->binaryData());
        map_msg.resolution(builder->resolution());
        map_msg.header().stamp(rdogm::convert::toRosTime(last_grid_us));
        version = builder->version();
      }
      if (writer.write(map_msg)) {
        published_version = version;
        published_once = true;
      }
    };
    auto save = [&]() -> bool {
      std::string bytes;
      std::uint64_t version = 0;
      {
        std::lock_guard<std::mutex> lock(map_mutex);
        bytes = builder->serializeFile();
        version = builder->version();
        last_bytes = builder->memoryBytes();
      }
      const auto t0 = Clock::now();
      const std::string err = rdogm::static_map::writeFileAtomic(opt.out, bytes);
      last_save_s = std::chrono::duration<double>(Clock::now() - t0).count();
      if (!err.empty()) {
        std::fprintf(stderr, "[%s] save failed: %s\n", kName, err.c_str());
        return false;
      }
      saved_version = version;
      return true;
    };

    const auto start = Clock::now();
    auto next_log = start + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(params.node.log_period_s));
    auto next_pub = start;
    auto next_save = start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(opt.save_period_s));
    std::uint64_t logged_columns = 0;
    while (!rdogm::dds::waitForShutdown(kPollPeriod)) {
      const auto now = Clock::now();
      if (now >= next_pub) {
        next_pub = now + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(params.node.publish_period_s));
        std::uint64_t version = 0;
        {
          std::lock_guard<std::mutex> lock(map_mutex);
          version = builder->version();
        }
        if (!published_once || version != published_version) publish();
      }
      if (now >= next_save) {
        next_save = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(opt.save_period_s));
        std::uint64_t version = 0;
        {
          std::lock_guard<std::mutex> lock(map_mutex);
          version = builder->version();
        }
        if (!saved_once || version != saved_version) saved_once = save() || saved_once;
      }
      if (now >= next_log) {
        next_log = now + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(params.node.log_period_s));
        std::size_t nodes = 0;
        {
          std::lock_guard<std::mutex> lock(map_mutex);
          nodes = builder->nodes();
        }
        const std::uint64_t cols = columns_integrated.load();
        std::printf(
            "[%s] grids %llu received, %llu integrated, %llu dropped; cells integrated "
            "%llu (+%llu); map %zu nodes, %.2f MB (at last save, %.3f s); grid writers "
            "matched %d\n",
            kName, static_cast<unsigned long long>(grids_received.load()),
            static_cast<unsigned long long>(grids_integrated.load()),
            static_cast<unsigned long long>(queue.dropped()), static_cast<unsigned long long>(cols),
            static_cast<unsigned long long>(cols - logged_columns), nodes,
            static_cast<double>(last_bytes) / kBytesPerMb, last_save_s, reader->matchedWriters());
        std::fflush(stdout);
        logged_columns = cols;
      }
    }

    // Shutdown: stop receiving, integrate what is queued, then save and publish once more.
    reader.reset();
    queue.close();
    worker.join();
    const bool saved = save();
    publish();
    writer.waitForAcknowledgments(kAckTimeout);
    std::printf(
        "[%s] shutdown (signal %d): %llu grids integrated, %llu received, %llu dropped; map "
        "%zu nodes, %.2f MB, saved '%s' in %.3f s\n",
        kName, rdogm::dds::shutdownSignal(),
        static_cast<unsigned long long>(grids_integrated.load()),
        static_cast<unsigned long long>(grids_received.load()),
        static_cast<unsigned long long>(queue.dropped()), builder->nodes(),
        static_cast<double>(last_bytes) / kBytesPerMb, opt.out.c_str(), last_save_s);
    std::fflush(stdout);
    if (!saved) return 1;
  } catch (const rdogm::dds::DdsError& e) {
    std::cerr << kName << ": " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
