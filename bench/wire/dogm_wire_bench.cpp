// dogm_wire_bench: end-to-end latency from a RadarScan written on
// rt/radar/scan to the DynamicGrid of that scan received on rt/dogm/grid, through the real
// dogm_node process, over loopback Fast DDS. Also the occupancy view (rt/dogm/occupancy) and the
// OctoMap view (rt/static_map/octomap from static_map_exporter), per transport profile.
//
// The bench process writes the scans and receives the grids, so both times come from one clock
// (steady_clock = CLOCK_MONOTONIC); dogm_node --timing-csv gives the times of its stages on the
// same clock, which splits the latency into scan delivery, filter cycle, conversion, write and
// grid delivery. Scans come from a deterministic synthetic street at the paper's scale (five
// radars, about 1000 detections per cycle of five scans; synthetic_scene.hpp) or from a dogm_sim
// dataset (urban scenario, the paper's five radars) read with the project's RadarScenes reader;
// they are written at --rate scans per second. Each gives one grid (dogm_node --grid-rate 0), or
// with --grid-rate the node publishes the states its OutputSchedule picks, and the bench expects
// exactly those. --with-recorder adds dogm_recorder as a fourth process; CPU and RSS of every
// process are reported.
//
// Exit code 0 when every run delivered every grid and reported latencies, 1 otherwise, 2 for bad
// arguments or inputs. Run it inside scripts/netns.sh (DDS on loopback only).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/lossless_write.hpp"
#include "rdogm/dds/shutdown.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/dogm/output_schedule.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/DynamicObjectArrayPubSubTypes.h"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"
#include "synthetic_scene.hpp"

#ifndef RDOGM_CONFIG_DIR
#define RDOGM_CONFIG_DIR "config"
#endif
#ifndef RDOGM_SOURCE_DIR
#define RDOGM_SOURCE_DIR "."
#endif

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;
constexpr const char* kName = "dogm_wire_bench";
/// Scans per simulated second of the paper's sensor set (18 Hz front + 4 × 20 Hz corners).
constexpr double kPaperScansPerSecond = 98.0;

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- statistics ---------------------------------------------------------------------------

struct Summary {
  std::size_t n = 0;
  double median = 0, p99 = 0, max = 0, mean = 0;
};

/// Nearest-rank percentiles of `v` (milliseconds).
Summary summarize(std::vector<double> v) {
  Summary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto rank = [&](double q) {
    const auto r = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(r, 1, v.size()) - 1];
  };
  s.median = rank(0.5);
  s.p99 = rank(0.99);
  s.max = v.back();
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  return s;
}

Json toJson(const Summary& s) {
  Json j;
  j["n"] = s.n;
  j["median"] = s.median;
  j["p99"] = s.p99;
  j["max"] = s.max;
  j["mean"] = s.mean;
  return j;
}

// ---- child processes ----------------------------------------------------------------------

struct Child {
  pid_t pid = -1;
  fs::path log;
  int exit_code = 0;  ///< once reaped: exit code or 128 + signal
};

int decodeStatus(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

/// True while the child runs; reaps it (keeping its exit code) once it has ended.
bool alive(Child& c) {
  if (c.pid <= 0) return false;
  int status = 0;
  if (waitpid(c.pid, &status, WNOHANG) != c.pid) return true;
  c.exit_code = decodeStatus(status);
  c.pid = -1;
  return false;
}

/// Starts args[0] with stdout and stderr into `log` (fork + exec; only async-signal-safe calls in
/// the child, since this process runs Fast DDS threads).
Child spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(126);
    dup2(fd, 1);
    dup2(fd, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (pid < 0) throw std::runtime_error("fork failed");
  return Child{pid, log};
}

/// Exit code, 128 + signal, or -1 on timeout (the child is then killed).
int waitChild(Child& c, std::chrono::milliseconds timeout) {
  if (c.pid <= 0) return c.exit_code;
  const auto deadline = Clock::now() + timeout;
  int status = 0;
  while (true) {
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) break;
    if (Clock::now() >= deadline) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, &status, 0);
      c.pid = -1;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  c.pid = -1;
  c.exit_code = decodeStatus(status);
  return c.exit_code;
}

/// User + system CPU seconds of a running process (/proc/PID/stat), or -1.
double cpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return -1;
  const auto close = line.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream fields(line.substr(close + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && (fields >> f); ++i) {  // field 3 is the state
    if (i == 14) utime = std::stod(f);
    if (i == 15) stime = std::stod(f);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

/// Resident set size of a running process in MiB (/proc/PID/status VmRSS), or -1.
double rssMiB(pid_t pid) {
  std::ifstream in(pid > 0 ? "/proc/" + std::to_string(pid) + "/status" : "/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.0;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return -1;
}

/// RSS of one process over a run: after the warm-up, at the end, the largest sample.
struct RssTrack {
  double after_warmup = -1, end = -1, max = -1;
  void sample(double v, bool warm) {
    if (v < 0) return;
    if (warm && after_warmup < 0) after_warmup = v;
    end = v;
    max = std::max(max, v);
  }
};

double selfCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", a, b, c);
  return buf;
}

// ---- options and inputs -------------------------------------------------------------------

struct Options {
  std::string source = "synthetic";
  int detections_per_cycle = 1000;
  int moving_targets = 2;
  std::string bin_dir, node, exporter, sim, recorder;
  bool with_recorder = false;  ///< dogm_recorder scores the run (sim or dataset source)
  std::string dataset, sequence = "sequence_1";
  bool dataset_given = false;
  std::string scenario = "urban", sensors = "paper";
  double duration_s = 60.0;
  double rate_hz = 20.0;
  double warmup_s = 2.0;
  std::vector<std::string> transports{"shm", "udp"};
  std::vector<std::string> views{"off", "on"};
  double occupancy_rate_hz = 0.0;
  /// dogm_node --grid-rate with objects with each grid; unset: a grid and objects per scan.
  std::optional<double> grid_rate_hz;
  std::string grid_reader = "all";
  std::optional<int> domain;
  std::string json_out, work_dir;
  bool keep_work_dir = false;
  std::string node_config;
};

struct Transport {
  std::string name;
  std::string profiles;
};

Transport resolveTransport(const std::string& spec) {
  const std::string dir = std::string(RDOGM_CONFIG_DIR) + "/dds/";
  if (spec == "shm") return {spec, dir + "shm_large.xml"};
  if (spec == "udp") return {spec, dir + "loopback_udp.xml"};
  if (spec == "shm_only") return {spec, dir + "shm_only.xml"};
  if (!fs::exists(spec)) {
    throw BadInput("--transports: '" + spec +
                   "' is neither shm, udp, shm_only nor a profiles file");
  }
  return {fs::path(spec).stem().string(), spec};
}

/// One scan ready to write, and its dataset time.
struct Scan {
  rdogm_msgs::msg::RadarScan msg;
  std::int64_t stamp_us = 0;
};

std::vector<Scan> synthetic(std::size_t count, const Options& opt) {
  rdogm::wire_bench::SyntheticOptions so;
  so.detections_per_cycle = opt.detections_per_cycle;
  so.moving_targets = opt.moving_targets;
  std::vector<Scan> scans;
  for (const auto& data : rdogm::wire_bench::syntheticScans(count, so)) {
    Scan s;
    s.stamp_us = data.timestamp_us;
    rdogm::convert::toMsg(data, s.msg);
    scans.push_back(std::move(s));
  }
  return scans;
}

std::vector<Scan> loadScans(const std::string& dataset_dir, const std::string& sequence,
                            std::size_t max_scans, double max_span_s) {
  const auto options = rdogm::radarscenes::ReaderOptions::fromYaml(std::string(RDOGM_CONFIG_DIR) +
                                                                   "/sim/radarscenes_reader.yaml");
  const auto dataset = rdogm::radarscenes::Dataset::open(dataset_dir, options);
  auto reader = rdogm::radarscenes::SequenceReader::open(dataset, sequence);
  std::vector<Scan> scans;
  rdogm::radarscenes::ScanRecord record;
  while (scans.size() < max_scans && reader.next(record)) {
    if (!scans.empty() &&
        static_cast<double>(record.scan.timestamp_us - scans.front().stamp_us) * 1e-6 >=
            max_span_s) {
      break;
    }
    Scan s;
    s.stamp_us = record.scan.timestamp_us;
    rdogm::convert::toMsg(record.scan, s.msg);
    scans.push_back(std::move(s));
  }
  return scans;
}

// ---- one run ------------------------------------------------------------------------------

/// Stage times of one scan as dogm_node wrote them (--timing-csv), ns on the shared clock.
struct NodeRow {
  std::int64_t taken = 0, converted = 0, updated = 0, extracted = 0, snapshot = 0, grid_msg = 0,
               grid_written = 0, objects_written = 0, occupancy_written = 0;
  std::size_t detections = 0, particles = 0;
};

std::unordered_map<std::int64_t, NodeRow> readNodeTiming(const fs::path& csv) {
  std::unordered_map<std::int64_t, NodeRow> rows;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    long long v[12] = {};
    if (std::sscanf(line.c_str(), "%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld,%lld",
                    &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10],
                    &v[11]) != 12) {
      continue;
    }
    NodeRow r{v[1],
              v[2],
              v[3],
              v[4],
              v[5],
              v[6],
              v[7],
              v[8],
              v[9],
              static_cast<std::size_t>(v[10]),
              static_cast<std::size_t>(v[11])};
    rows[v[0]] = r;
  }
  return rows;
}

struct Received {
  std::int64_t stamp_us = 0;
  std::int64_t t_ns = 0;
  std::size_t bytes = 0;
};

/// Thread-safe log of samples received on one topic (DDS listener threads append).
class ReceiveLog {
 public:
  void add(std::int64_t stamp_us, std::size_t bytes) {
    const std::int64_t t = nowNs();
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.push_back(Received{stamp_us, t, bytes});
  }
  std::vector<Received> samples() {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  std::size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_.size();
  }
  void reserve(std::size_t n) { samples_.reserve(n); }

 private:
  std::mutex mutex_;
  std::vector<Received> samples_;
};

struct RunResult {
  std::string transport, profiles, views;
  std::string load_before, load_after;
  std::size_t sent = 0, received = 0, lost = 0, duplicates = 0, unknown = 0, late_writes = 0;
  std::size_t expected = 0;  ///< grids (and objects) the node publishes for the scans sent
  /// Timed scans that waited for the node longer than one scan period (the node was behind).
  std::size_t behind = 0;
  double stream_s = 0;
  Summary e2e, not_cycle, write_call, objects_latency;
  std::size_t objects_received = 0;
  std::map<std::string, Summary> stages;  // node stages, in milliseconds
  std::size_t grid_bytes = 0;
  std::size_t mean_detections = 0, mean_particles = 0;
  // views
  bool views_on = false;
  std::size_t occupancy_received = 0, occupancy_bytes = 0;
  Summary occupancy_latency, occupancy_after_grid;
  std::size_t octomap_received = 0, octomap_bytes = 0;
  Summary octomap_age;
  double node_cpu = -1, exporter_cpu = -1, bench_cpu = -1;  // percent of one core
  double recorder_cpu = -1;
  int recorder_exit = 0;
  RssTrack node_rss, exporter_rss, recorder_rss, bench_rss;  // MiB
  Summary write_lateness;  ///< scan write() start after its due time, ms
  int node_exit = 0, exporter_exit = 0;
  std::string node_status;  // last status line of the node
  bool ok = false;
  std::string problem;
};

double ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }

std::int64_t stampUs(const builtin_interfaces::msg::Time& t) {
  return rdogm::convert::fromRosTime(t);
}

std::string lastStatusLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("cycle median") != std::string::npos) last = line;
  }
  return last;
}

RunResult runOne(const Options& opt, const Transport& tr, const std::string& views,
                 const std::vector<Scan>& scans, int domain, const fs::path& work) {
  RunResult res;
  res.transport = tr.name;
  res.profiles = tr.profiles;
  res.views = views;
  res.views_on = views == "on";
  const std::string tag = tr.name + "_views_" + views;
  const fs::path node_csv = work / (tag + "_node_timing.csv");
  const std::string domain_arg = std::to_string(domain);
  std::fprintf(stderr, "%s: run %s: %zu scans at %s, domain %d\n", kName, tag.c_str(), scans.size(),
               opt.rate_hz > 0 ? (std::to_string(opt.rate_hz) + " Hz").c_str() : "dataset timing",
               domain);

  std::vector<std::string> node_args{opt.node,          "--domain",     domain_arg,
                                     "--profiles",      tr.profiles,    "--timing-csv",
                                     node_csv.string(), "--log-period", "1"};
  if (!opt.node_config.empty()) {
    node_args.push_back("--config");
    node_args.push_back(opt.node_config);
  }
  if (opt.grid_rate_hz) {
    node_args.insert(node_args.end(),
                     {"--grid-rate", std::to_string(*opt.grid_rate_hz), "--objects", "with_grid"});
  } else {
    node_args.insert(node_args.end(), {"--grid-rate", "0", "--objects", "every_scan"});
  }
  if (res.views_on) {
    node_args.push_back("--occupancy-rate");
    node_args.push_back(std::to_string(opt.occupancy_rate_hz));
  } else {
    node_args.push_back("--no-occupancy");
  }

  Child node = spawn(node_args, work / (tag + "_node.log"));
  Child exporter;
  if (res.views_on) {
    exporter = spawn({opt.exporter, "--out", (work / (tag + "_map.bt")).string(), "--domain",
                      domain_arg, "--profiles", tr.profiles, "--save-period", "3600"},
                     work / (tag + "_exporter.log"));
  }

  Child recorder;
  if (opt.with_recorder) {
    recorder = spawn(
        {opt.recorder, "--dataset", opt.dataset, "--sequence", opt.sequence, "--out",
         (work / (tag + "_recorder")).string(), "--domain", domain_arg, "--profiles", tr.profiles},
        work / (tag + "_recorder.log"));
  }

  std::unordered_map<std::int64_t, std::size_t> index_of;
  for (std::size_t k = 0; k < scans.size(); ++k) index_of[scans[k].stamp_us] = k;
  // The scans whose grid and objects the node publishes while it runs (the node's own rule on
  // the same stamps; every scan without --grid-rate).
  std::vector<bool> expected(scans.size(), true);
  if (opt.grid_rate_hz) {
    rdogm::dogm::OutputSchedule schedule(*opt.grid_rate_hz);
    for (std::size_t k = 0; k < scans.size(); ++k) expected[k] = schedule.due(scans[k].stamp_us);
  }
  std::vector<std::int64_t> t_write(scans.size(), 0), t_write_done(scans.size(), 0);
  ReceiveLog grids, objects, occupancy, octomaps;
  grids.reserve(scans.size() + 16);
  objects.reserve(scans.size() + 16);
  occupancy.reserve(scans.size() + 16);
  double node_cpu0 = 0, exporter_cpu0 = 0, bench_cpu0 = 0;
  Clock::time_point stream_start, stream_end;
  {
    rdogm::dds::ParticipantOptions po;
    po.domain_id = domain;
    po.name = kName;
    po.profiles_file = tr.profiles;
    rdogm::dds::Participant participant(po);
    namespace topics = rdogm::dds::topics;
    rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType> scan_writer(
        participant, topics::kRadarScan, topics::radarScanLosslessQos());
    rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType> grid_reader(
        participant, topics::kGrid,
        opt.grid_reader == "all" ? topics::gridReaderAllQos() : topics::gridReaderQos(),
        [&](const rdogm_msgs::msg::DynamicGrid& g) {
          grids.add(stampUs(g.header().stamp()),
                    4 * g.p_unknown().size() + 24 * g.vel_cells().size());
        });
    rdogm::dds::Reader<rdogm_msgs::msg::DynamicObjectArrayPubSubType> objects_reader(
        participant, topics::kObjects, topics::objectsLosslessQos(),
        [&](const rdogm_msgs::msg::DynamicObjectArray& a) {
          objects.add(stampUs(a.header().stamp()), a.objects().size());
        });
    std::optional<rdogm::dds::Reader<nav_msgs::msg::OccupancyGridPubSubType>> occupancy_reader;
    std::optional<rdogm::dds::Reader<octomap_msgs::msg::OctomapPubSubType>> octomap_reader;
    if (res.views_on) {
      occupancy_reader.emplace(participant, topics::kOccupancy, topics::occupancyQos(),
                               [&](const nav_msgs::msg::OccupancyGrid& g) {
                                 occupancy.add(stampUs(g.header().stamp()), g.data().size());
                               });
      octomap_reader.emplace(participant, topics::kOctomap, topics::octomapQos(),
                             [&](const octomap_msgs::msg::Octomap& m) {
                               octomaps.add(stampUs(m.header().stamp()), m.data().size());
                             });
    }
    // Every endpoint matched, or a child ended (bad config, ...), or 30 s passed.
    bool children_alive = true;
    const bool matched = rdogm::dds::detail::waitUntil(
        [&] {
          children_alive = alive(node) && (!res.views_on || alive(exporter)) &&
                           (!opt.with_recorder || alive(recorder));
          return !children_alive ||
                 (scan_writer.matchedReaders() >= 1 && grid_reader.matchedWriters() >= 1 &&
                  (!opt.with_recorder ||
                   readFile(recorder.log).find("ready") != std::string::npos) &&
                  objects_reader.matchedWriters() >= 1 &&
                  (!res.views_on || (occupancy_reader->matchedWriters() >= 1 &&
                                     octomap_reader->matchedWriters() >= 1)));
        },
        std::chrono::seconds(30));
    if (!children_alive) {
      const Child& dead =
          node.pid <= 0 ? node : (exporter.pid <= 0 && res.views_on ? exporter : recorder);
      std::string first;
      std::ifstream log(dead.log);
      std::getline(log, first);
      res.problem = dead.log.filename().string() + ": exited (" + std::to_string(dead.exit_code) +
                    "): " + first;
    } else if (!matched) {
      res.problem =
          "dogm_node (or the exporter) did not match within 30 s; see " + node.log.string();
    } else {
      // Matching is two-sided: give the node's writers time to see our readers (and the
      // exporter's grid reader) before the first, volatile grid.
      std::this_thread::sleep_for(std::chrono::seconds(1));
      res.load_before = loadAverage();
      node_cpu0 = cpuSeconds(node.pid);
      if (res.views_on) exporter_cpu0 = cpuSeconds(exporter.pid);
      double recorder_cpu0 = opt.with_recorder ? cpuSeconds(recorder.pid) : 0;
      bench_cpu0 = selfCpuSeconds();
      stream_start = Clock::now();
      // RSS of every process once a second, on a thread of its own.
      std::atomic<bool> sampling{true};
      std::thread sampler([&] {
        const auto warm = stream_start + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(opt.warmup_s));
        while (sampling) {
          const bool w = Clock::now() >= warm;
          res.node_rss.sample(rssMiB(node.pid), w);
          if (res.views_on) res.exporter_rss.sample(rssMiB(exporter.pid), w);
          if (opt.with_recorder) res.recorder_rss.sample(rssMiB(recorder.pid), w);
          res.bench_rss.sample(rssMiB(0), w);
          for (int i = 0; i < 10 && sampling; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(100));
          }
        }
      });
      std::vector<double> lateness;
      const auto period = std::chrono::duration<double>(opt.rate_hz > 0 ? 1.0 / opt.rate_hz : 0);
      rdogm::dds::LosslessWriteState scan_writes(rdogm::dds::LosslessPolicy{kName});
      for (std::size_t k = 0; k < scans.size() && !rdogm::dds::shutdownRequested(); ++k) {
        const auto offset =
            opt.rate_hz > 0
                ? period * static_cast<double>(k)
                : std::chrono::duration<double>(
                      static_cast<double>(scans[k].stamp_us - scans[0].stamp_us) * 1e-6);
        const auto due = stream_start + std::chrono::duration_cast<Clock::duration>(offset);
        std::this_thread::sleep_until(due);
        t_write[k] = nowNs();
        const double late_ms = ms(
            t_write[k] -
            std::chrono::duration_cast<std::chrono::nanoseconds>(due.time_since_epoch()).count());
        lateness.push_back(late_ms);
        if (late_ms > 5.0) ++res.late_writes;
        if (scan_writes.write(scan_writer, scans[k].msg) != rdogm::dds::WriteOutcome::kWritten) {
          break;
        }
        t_write_done[k] = nowNs();
        ++res.sent;
      }
      // Every grid, or 10 s after the last scan.
      res.expected = static_cast<std::size_t>(
          std::count(expected.begin(), expected.begin() + static_cast<long>(res.sent), true));
      const auto deadline = Clock::now() + std::chrono::seconds(10);
      while ((grids.size() < res.expected || objects.size() < res.expected) &&
             Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      stream_end = Clock::now();
      res.stream_s = std::chrono::duration<double>(stream_end - stream_start).count();
      const double nc = cpuSeconds(node.pid);
      if (nc >= 0) res.node_cpu = 100.0 * (nc - node_cpu0) / res.stream_s;
      if (res.views_on) {
        const double ec = cpuSeconds(exporter.pid);
        if (ec >= 0) res.exporter_cpu = 100.0 * (ec - exporter_cpu0) / res.stream_s;
      }
      if (opt.with_recorder) {
        const double rc = cpuSeconds(recorder.pid);
        if (rc >= 0) res.recorder_cpu = 100.0 * (rc - recorder_cpu0) / res.stream_s;
      }
      res.bench_cpu = 100.0 * (selfCpuSeconds() - bench_cpu0) / res.stream_s;
      res.load_after = loadAverage();
      sampling = false;
      sampler.join();
      res.write_lateness = summarize(lateness);
    }
    // Stop the node while our readers are still there (it waits for their acknowledgements).
    if (node.pid > 0) kill(node.pid, SIGINT);
    res.node_exit = waitChild(node, std::chrono::seconds(30));
    if (exporter.pid > 0) kill(exporter.pid, SIGINT);
    res.exporter_exit = waitChild(exporter, std::chrono::seconds(30));
    if (recorder.pid > 0) kill(recorder.pid, SIGINT);
    res.recorder_exit = waitChild(recorder, std::chrono::seconds(120));
  }
  res.node_status = lastStatusLine(work / (tag + "_node.log"));
  if (!res.problem.empty()) return res;

  // ---- grids: loss, end-to-end latency, and the node's stages -------------------------------
  const auto node_rows = readNodeTiming(node_csv);
  std::vector<std::size_t> count(scans.size(), 0);
  std::vector<std::int64_t> t_recv(scans.size(), 0);
  for (const Received& r : grids.samples()) {
    const auto it = index_of.find(r.stamp_us);
    if (it == index_of.end()) {
      ++res.unknown;
      continue;
    }
    if (count[it->second]++ > 0) {
      ++res.duplicates;
      continue;
    }
    t_recv[it->second] = r.t_ns;
    res.grid_bytes = r.bytes;
  }
  const std::int64_t warmup_end =
      t_write.empty() ? 0 : t_write[0] + static_cast<std::int64_t>(opt.warmup_s * 1e9);
  std::vector<double> e2e, not_cycle, write_call;
  std::map<std::string, std::vector<double>> stage;
  double sum_det = 0, sum_particles = 0;
  std::size_t n_rows = 0;
  for (std::size_t k = 0; k < res.sent; ++k) {
    if (!expected[k]) continue;
    if (count[k] == 0) {
      ++res.lost;
      continue;
    }
    ++res.received;
    if (t_write[k] < warmup_end) continue;
    const double total = ms(t_recv[k] - t_write[k]);
    e2e.push_back(total);
    write_call.push_back(ms(t_write_done[k] - t_write[k]));
    const auto it = node_rows.find(scans[k].stamp_us);
    if (it == node_rows.end() || it->second.grid_written == 0) continue;
    const NodeRow& n = it->second;
    // dogm_node publishes the grid before it extracts the objects; an older node (objects first)
    // is recognised by its times, so the bench can compare both.
    const bool objects_first = n.extracted < n.snapshot;
    // The occupancy view, when due, goes out between the grid and the extraction.
    const bool occupancy_between =
        n.occupancy_written > n.grid_written && n.occupancy_written < n.extracted;
    const std::int64_t extract_start =
        objects_first ? n.updated : (occupancy_between ? n.occupancy_written : n.grid_written);
    const double update = ms(n.updated - n.converted);
    const double extraction = ms(n.extracted - extract_start);
    stage["scan_delivery"].push_back(ms(n.taken - t_write[k]));
    if (opt.rate_hz > 0 && ms(n.taken - t_write[k]) > 1000.0 / opt.rate_hz) ++res.behind;
    stage["scan_convert"].push_back(ms(n.converted - n.taken));
    stage["filter_update"].push_back(update);
    stage["object_extraction"].push_back(extraction);
    stage["objects_before_grid"].push_back(objects_first ? extraction : 0.0);
    stage["snapshot"].push_back(ms(n.snapshot - (objects_first ? n.extracted : n.updated)));
    stage["grid_to_msg"].push_back(ms(n.grid_msg - n.snapshot));
    stage["grid_transport"].push_back(ms(t_recv[k] - n.grid_msg));
    stage["grid_write_call"].push_back(ms(n.grid_written - n.grid_msg));
    stage["objects_markers_write"].push_back(
        ms(n.objects_written - (objects_first ? n.grid_written : n.extracted)));
    if (occupancy_between) {
      stage["occupancy_to_msg_write"].push_back(ms(n.occupancy_written - n.grid_written));
    }
    not_cycle.push_back(total - update);
    sum_det += static_cast<double>(n.detections);
    sum_particles += static_cast<double>(n.particles);
    ++n_rows;
  }
  res.e2e = summarize(e2e);
  res.not_cycle = summarize(not_cycle);
  res.write_call = summarize(write_call);
  for (auto& [name, v] : stage) res.stages[name] = summarize(v);
  if (n_rows > 0) {
    res.mean_detections = static_cast<std::size_t>(sum_det / static_cast<double>(n_rows));
    res.mean_particles = static_cast<std::size_t>(sum_particles / static_cast<double>(n_rows));
  }

  // ---- objects (same scan stamps) ----------------------------------------------------------
  {
    std::vector<double> lat;
    std::vector<bool> seen(scans.size(), false);
    for (const Received& r : objects.samples()) {
      const auto it = index_of.find(r.stamp_us);
      if (it == index_of.end() || seen[it->second]) continue;
      seen[it->second] = true;
      ++res.objects_received;
      if (t_write[it->second] >= warmup_end) lat.push_back(ms(r.t_ns - t_write[it->second]));
    }
    res.objects_latency = summarize(lat);
  }

  // ---- views ---------------------------------------------------------------------------------
  if (res.views_on) {
    std::vector<double> occ, occ_after, age;
    std::vector<bool> seen(scans.size(), false);
    for (const Received& r : occupancy.samples()) {
      const auto it = index_of.find(r.stamp_us);
      if (it == index_of.end() || seen[it->second]) continue;
      seen[it->second] = true;
      ++res.occupancy_received;
      res.occupancy_bytes = r.bytes;
      const std::size_t k = it->second;
      if (t_write[k] < warmup_end) continue;
      occ.push_back(ms(r.t_ns - t_write[k]));
      if (t_recv[k] > 0) occ_after.push_back(ms(r.t_ns - t_recv[k]));
    }
    const std::int64_t end_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(stream_end.time_since_epoch()).count();
    for (const Received& r : octomaps.samples()) {
      const auto it = index_of.find(r.stamp_us);
      if (it == index_of.end() || r.t_ns > end_ns) continue;  // the shutdown map is not timed
      ++res.octomap_received;
      res.octomap_bytes = std::max(res.octomap_bytes, r.bytes);
      age.push_back(ms(r.t_ns - t_write[it->second]));
    }
    res.occupancy_latency = summarize(occ);
    res.occupancy_after_grid = summarize(occ_after);
    res.octomap_age = summarize(age);
  }

  res.ok = res.sent == scans.size() && res.lost == 0 && res.objects_received >= res.expected &&
           res.e2e.n > 0 && res.node_exit == 0 && (!res.views_on || res.exporter_exit == 0) &&
           (!opt.with_recorder || res.recorder_exit == 0);
  if (!res.ok) {
    std::ostringstream why;
    why << "sent " << res.sent << "/" << scans.size() << ", grids expected " << res.expected
        << ", grids lost " << res.lost << ", objects received " << res.objects_received
        << ", latencies " << res.e2e.n << ", dogm_node exit " << res.node_exit;
    if (res.views_on) why << ", exporter exit " << res.exporter_exit;
    if (opt.with_recorder) why << ", recorder exit " << res.recorder_exit;
    res.problem = why.str();
  }
  return res;
}

// ---- report -------------------------------------------------------------------------------

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  }
  return "unknown";
}

void printReport(const std::vector<RunResult>& runs) {
  std::printf("\n%-9s %-5s %6s %6s %5s | %-22s | %-17s | %-15s | %-21s | %-13s | %s\n", "transport",
              "views", "sent", "recv", "lost", "grid e2e med/p99/max", "update med/p99",
              "e2e-update med/p99", "occupancy e2e med/p99", "octomap age",
              "CPU % node/exporter/bench");
  for (const RunResult& r : runs) {
    const Summary& c = r.stages.count("filter_update") ? r.stages.at("filter_update") : Summary{};
    char occ[64] = "-", oct[64] = "-", cpu[64];
    if (r.views_on) {
      std::snprintf(occ, sizeof occ, "%zu: %.1f / %.1f", r.occupancy_received,
                    r.occupancy_latency.median, r.occupancy_latency.p99);
      std::snprintf(oct, sizeof oct, "%zu: %.0f ms", r.octomap_received, r.octomap_age.median);
      std::snprintf(cpu, sizeof cpu, "%.0f / %.0f / %.0f", r.node_cpu, r.exporter_cpu, r.bench_cpu);
    } else {
      std::snprintf(cpu, sizeof cpu, "%.0f / - / %.0f", r.node_cpu, r.bench_cpu);
    }
    std::printf(
        "%-9s %-5s %6zu %6zu %5zu | %6.2f %6.2f %7.2f | %7.2f %8.2f | %6.2f %8.2f | %-21s | %-13s "
        "| %s\n",
        r.transport.c_str(), r.views.c_str(), r.sent, r.received, r.lost, r.e2e.median, r.e2e.p99,
        r.e2e.max, c.median, c.p99, r.not_cycle.median, r.not_cycle.p99, occ, oct, cpu);
  }
  const char* order[] = {"scan_delivery",
                         "scan_convert",
                         "filter_update",
                         "objects_before_grid",
                         "snapshot",
                         "grid_to_msg",
                         "grid_transport",
                         "grid_write_call",
                         "occupancy_to_msg_write",
                         "object_extraction",
                         "objects_markers_write"};
  std::printf(
      "\nstage medians (p99) in ms: the grid e2e is the sum of the first seven; grid_transport is "
      "write() start to received (write() may return after the reader has the sample)\n%-22s",
      "stage");
  for (const RunResult& r : runs) std::printf(" %20s", (r.transport + "/" + r.views).c_str());
  std::printf("\n");
  for (const char* s : order) {
    std::printf("%-22s", s);
    for (const RunResult& r : runs) {
      const auto it = r.stages.find(s);
      if (it == r.stages.end()) {
        std::printf(" %20s", "-");
      } else {
        char buf[48];
        std::snprintf(buf, sizeof buf, "%.2f (%.2f)", it->second.median, it->second.p99);
        std::printf(" %20s", buf);
      }
    }
    std::printf("\n");
  }
  std::printf("%-22s", "scan write() call");
  for (const RunResult& r : runs) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.2f (%.2f)", r.write_call.median, r.write_call.p99);
    std::printf(" %20s", buf);
  }
  std::printf("\n\n");
  for (const RunResult& r : runs) {
    std::printf(
        "%s/%s: objects e2e median %.2f ms, p99 %.2f ms (%zu received); grid %zu B, %zu "
        "detections/scan, %zu particles, occupancy %zu B, octomap %zu B, scans that waited "
        "longer than a period (node behind) %zu of %zu, late writes %zu, load %s -> %s%s%s\n",
        r.transport.c_str(), r.views.c_str(), r.objects_latency.median, r.objects_latency.p99,
        r.objects_received, r.grid_bytes, r.mean_detections, r.mean_particles, r.occupancy_bytes,
        r.octomap_bytes, r.behind, r.e2e.n, r.late_writes, r.load_before.c_str(),
        r.load_after.c_str(), r.ok ? "" : "  FAILED: ", r.ok ? "" : r.problem.c_str());
    std::printf(
        "%s/%s: scan write lateness median %.2f ms, p99 %.2f ms, max %.2f ms; grids expected "
        "%zu; recorder CPU %.0f %%; RSS MiB after warm-up -> end (max): node %.0f -> %.0f (%.0f), "
        "exporter %.0f -> %.0f (%.0f), recorder %.0f -> %.0f (%.0f), bench %.0f -> %.0f (%.0f)\n",
        r.transport.c_str(), r.views.c_str(), r.write_lateness.median, r.write_lateness.p99,
        r.write_lateness.max, r.expected, r.recorder_cpu, r.node_rss.after_warmup, r.node_rss.end,
        r.node_rss.max, r.exporter_rss.after_warmup, r.exporter_rss.end, r.exporter_rss.max,
        r.recorder_rss.after_warmup, r.recorder_rss.end, r.recorder_rss.max,
        r.bench_rss.after_warmup, r.bench_rss.end, r.bench_rss.max);
  }
  std::fflush(stdout);
}

Json toJson(const RunResult& r) {
  Json j;
  j["transport"] = r.transport;
  j["profiles"] = r.profiles;
  j["views"] = r.views;
  j["ok"] = r.ok;
  if (!r.problem.empty()) j["problem"] = r.problem;
  j["sent"] = r.sent;
  j["grids_expected"] = r.expected;
  j["received"] = r.received;
  j["lost"] = r.lost;
  j["duplicates"] = r.duplicates;
  j["unknown_stamps"] = r.unknown;
  j["late_writes"] = r.late_writes;
  j["scans_node_behind"] = r.behind;
  j["stream_s"] = r.stream_s;
  j["grid_bytes"] = r.grid_bytes;
  j["mean_detections_per_scan"] = r.mean_detections;
  j["mean_particles"] = r.mean_particles;
  j["grid_latency_ms"] = toJson(r.e2e);
  j["grid_latency_minus_filter_update_ms"] = toJson(r.not_cycle);
  j["scan_write_call_ms"] = toJson(r.write_call);
  j["objects"] = {{"received", r.objects_received}, {"latency_ms", toJson(r.objects_latency)}};
  Json st;
  for (const auto& [name, s] : r.stages) st[name] = toJson(s);
  j["stages_ms"] = st;
  if (r.views_on) {
    j["occupancy"] = {{"received", r.occupancy_received},
                      {"bytes", r.occupancy_bytes},
                      {"latency_ms", toJson(r.occupancy_latency)},
                      {"after_grid_ms", toJson(r.occupancy_after_grid)}};
    j["octomap"] = {{"received", r.octomap_received},
                    {"max_bytes", r.octomap_bytes},
                    {"age_ms", toJson(r.octomap_age)}};
  }
  const auto rss = [](const RssTrack& t) {
    return Json{{"after_warmup", t.after_warmup}, {"end", t.end}, {"max", t.max}};
  };
  j["rss_mib"] = {{"dogm_node", rss(r.node_rss)},
                  {"static_map_exporter", rss(r.exporter_rss)},
                  {"dogm_recorder", rss(r.recorder_rss)},
                  {"bench", rss(r.bench_rss)}};
  j["scan_write_lateness_ms"] = toJson(r.write_lateness);
  j["cpu_percent"] = {{"dogm_node", r.node_cpu},
                      {"dogm_recorder", r.recorder_cpu},
                      {"static_map_exporter", r.views_on ? Json(r.exporter_cpu) : Json()},
                      {"bench", r.bench_cpu}};
  j["load_average"] = {{"before", r.load_before}, {"after", r.load_after}};
  j["node_status_line"] = r.node_status;
  return j;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", kName, message.c_str());
  return 2;
}

/// The source tree's commit ("+" when it has uncommitted changes), for the record.
std::string sourceCommit() {
  auto run = [](const std::string& cmd) {
    std::string out;
    if (std::FILE* p = popen(cmd.c_str(), "r")) {
      char buf[128];
      while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
      pclose(p);
    }
    return out;
  };
  const std::string git = std::string("git -C '") + RDOGM_SOURCE_DIR + "' ";
  std::string head = run(git + "rev-parse --short HEAD 2>/dev/null");
  while (!head.empty() && (head.back() == '\n' || head.back() == ' ')) head.pop_back();
  if (head.empty()) return "unknown";
  const bool dirty = !run(git + "status --porcelain --untracked-files=no 2>/dev/null").empty();
  return dirty ? head + "+" : head;
}

std::string selfDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{
      "dogm_wire_bench: end-to-end latency RadarScan -> dogm_node -> DynamicGrid over loopback "
      "Fast DDS, with the occupancy and OctoMap views, per transport. Run it inside "
      "scripts/netns.sh.",
      kName};
  app.add_option("--bin-dir", opt.bin_dir,
                 "folder of dogm_node, static_map_exporter and dogm_sim (default: this binary's)");
  app.add_option("--node", opt.node, "dogm_node executable (default: BIN_DIR/dogm_node)");
  app.add_option("--exporter", opt.exporter, "static_map_exporter executable");
  app.add_flag("--with-recorder", opt.with_recorder,
               "dogm_recorder scores each run as a fourth process (source sim or --dataset)");
  app.add_option("--recorder", opt.recorder, "dogm_recorder executable");
  app.add_option("--sim", opt.sim, "dogm_sim executable (used when --dataset is not given)");
  app.add_option("--source", opt.source,
                 "synthetic: a deterministic street at the paper's scale; sim: a dogm_sim "
                 "dataset (or --dataset)")
      ->check(CLI::IsMember({"synthetic", "sim"}))
      ->capture_default_str();
  app.add_option("--detections", opt.detections_per_cycle,
                 "synthetic: detections per cycle of five scans")
      ->check(CLI::Range(5, 100000))
      ->capture_default_str();
  app.add_option("--targets", opt.moving_targets, "synthetic: moving cars")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  app.add_option("--dataset", opt.dataset,
                 "RadarScenes-layout dataset (implies --source sim; default with --source sim: "
                 "dogm_sim --scenario SCENARIO --sensors SENSORS into the work folder)");
  app.add_option("--sequence", opt.sequence, "sequence of the dataset")->capture_default_str();
  app.add_option("--scenario", opt.scenario, "dogm_sim scenario")->capture_default_str();
  app.add_option("--sensors", opt.sensors, "dogm_sim sensor set")->capture_default_str();
  app.add_option("--node-config", opt.node_config,
                 "dogm_node --config (default: config/dogm.yaml)");
  app.add_option("--duration", opt.duration_s, "seconds of scans per run")
      ->check(CLI::Range(0.5, 3600.0))
      ->capture_default_str();
  app.add_option("--rate", opt.rate_hz,
                 "scans written per second, each giving one grid (0: the dataset's own timing, "
                 "about 98 scans/s for the paper sensors)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--warmup", opt.warmup_s,
                 "seconds at the start of each run left out of the latency statistics (never "
                 "out of the loss count)")
      ->check(CLI::Range(0.0, 3600.0))
      ->capture_default_str();
  app.add_option("--transports", opt.transports,
                 "shm (config/dds/shm_large.xml), udp (loopback_udp.xml), shm_only, or profile "
                 "files")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--views", opt.views,
                 "off: grid only (dogm_node --no-occupancy, no exporter); on: occupancy after "
                 "every update plus static_map_exporter")
      ->delimiter(',')
      ->check(CLI::IsMember({"off", "on"}))
      ->capture_default_str();
  app.add_option("--occupancy-rate", opt.occupancy_rate_hz,
                 "dogm_node --occupancy-rate with views on (0: after every update)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--grid-rate", opt.grid_rate_hz,
                 "dogm_node --grid-rate HZ with objects with each grid (default: a grid and "
                 "objects for every scan, --grid-rate 0 --objects every_scan)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--grid-reader", opt.grid_reader,
                 "all: lossless reader like the recorder (bounded KEEP_ALL); last1: a viewer's "
                 "keep last 1")
      ->check(CLI::IsMember({"all", "last1"}))
      ->capture_default_str();
  app.add_option("--domain", opt.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)");
  app.add_option("--json", opt.json_out, "write the results as JSON to this file");
  app.add_option("--work-dir", opt.work_dir,
                 "folder for the dataset, logs and node timing (default: a temporary folder, "
                 "removed unless --keep-work-dir or a run failed)");
  app.add_flag("--keep-work-dir", opt.keep_work_dir, "keep the work folder");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(e.what());
  }

  const std::string bin = opt.bin_dir.empty() ? selfDir() : opt.bin_dir;
  if (opt.node.empty()) opt.node = bin + "/dogm_node";
  if (opt.exporter.empty()) opt.exporter = bin + "/static_map_exporter";
  if (opt.sim.empty()) opt.sim = bin + "/dogm_sim";
  if (opt.recorder.empty()) opt.recorder = bin + "/dogm_recorder";
  const bool any_views = std::find(opt.views.begin(), opt.views.end(), "on") != opt.views.end();
  int domain = 0;
  std::vector<Transport> transports;
  try {
    domain = rdogm::dds::resolveDomainId(opt.domain);
    for (const auto& t : opt.transports) transports.push_back(resolveTransport(t));
    auto executable = [](const std::string& path, const char* what) {
      if (access(path.c_str(), X_OK) != 0)
        throw BadInput(std::string(what) + ": cannot run '" + path + "'");
    };
    executable(opt.node, "--node");
    if (any_views) executable(opt.exporter, "--exporter");
    opt.dataset_given = !opt.dataset.empty();
    if (opt.dataset_given) opt.source = "sim";
    if (opt.source == "sim" && opt.dataset.empty()) executable(opt.sim, "--sim");
    if (opt.with_recorder) {
      if (opt.source != "sim") throw BadInput("--with-recorder: needs --source sim or --dataset");
      executable(opt.recorder, "--recorder");
    }
  } catch (const std::exception& e) {
    return fail(e.what());
  }

  fs::path work;
  bool temp_work = false;
  if (opt.work_dir.empty()) {
    std::string tmpl = (fs::temp_directory_path() / "dogm_wire_bench_XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) return fail("cannot create a temporary folder");
    work = tmpl;
    temp_work = true;
  } else {
    std::error_code ec;
    fs::create_directories(opt.work_dir, ec);
    if (ec) return fail("--work-dir: cannot create '" + opt.work_dir + "'");
    work = opt.work_dir;
  }

  // Scans: the given dataset, or a fresh simulation just long enough.
  const std::size_t wanted = opt.rate_hz > 0
                                 ? static_cast<std::size_t>(std::ceil(opt.rate_hz * opt.duration_s))
                                 : static_cast<std::size_t>(-1);
  constexpr double kSyntheticScanPeriodS = 0.014;
  std::vector<Scan> scans;
  if (opt.source == "synthetic") {
    scans = synthetic(
        opt.rate_hz > 0 ? wanted : static_cast<std::size_t>(opt.duration_s / kSyntheticScanPeriodS),
        opt);
  } else if (opt.dataset.empty()) {
    const double sim_s =
        (opt.rate_hz > 0 ? static_cast<double>(wanted) / kPaperScansPerSecond : opt.duration_s) +
        2.0;
    const fs::path ds = work / "dataset";
    Child sim = spawn({opt.sim, "--scenario", opt.scenario, "--sensors", opt.sensors, "--duration",
                       std::to_string(sim_s), "--out", ds.string()},
                      work / "dogm_sim.log");
    const int rc = waitChild(sim, std::chrono::minutes(10));
    if (rc != 0) {
      return fail("dogm_sim failed (exit " + std::to_string(rc) +
                  "): " + readFile(work / "dogm_sim.log"));
    }
    opt.dataset = ds.string();
  }
  if (opt.source == "sim") {
    try {
      scans = loadScans(opt.dataset, opt.sequence, wanted, opt.rate_hz > 0 ? 1e30 : opt.duration_s);
    } catch (const std::exception& e) {
      return fail(std::string("--dataset: ") + e.what());
    }
  }
  if (scans.empty()) return fail("--dataset: no scans in " + opt.sequence);
  if (opt.rate_hz > 0 && scans.size() < wanted) {
    std::fprintf(stderr, "%s: the sequence has only %zu of the %zu scans wanted; using them\n",
                 kName, scans.size(), wanted);
  }
  std::size_t detections = 0;
  for (const Scan& s : scans) detections += s.msg.detections().size();
  const double span_s = static_cast<double>(scans.back().stamp_us - scans.front().stamp_us) * 1e-6;

  rdogm::dds::installShutdownHandlers();
  std::vector<RunResult> runs;
  const std::string load_start = loadAverage();
  for (const Transport& t : transports) {
    for (const std::string& v : opt.views) {
      if (rdogm::dds::shutdownRequested()) break;
      try {
        runs.push_back(runOne(opt, t, v, scans, domain, work));
      } catch (const std::exception& e) {
        RunResult r;
        r.transport = t.name;
        r.views = v;
        r.problem = e.what();
        runs.push_back(r);
      }
      if (!runs.back().ok) {
        std::fprintf(stderr, "%s: run %s/%s failed: %s\n", kName, t.name.c_str(), v.c_str(),
                     runs.back().problem.c_str());
      }
    }
  }

  const std::string source =
      opt.source == "synthetic"
          ? "synthetic street, " + std::to_string(opt.moving_targets) + " moving cars"
          : (opt.dataset_given ? opt.dataset : "dogm_sim " + opt.scenario + "/" + opt.sensors);
  std::printf(
      "%s: %zu scans (%.1f detections/scan, %.1f s of data: %s) at %s per run, grid "
      "from config/dogm.yaml; %s, %ld cores, load %s at start\n",
      kName, scans.size(), static_cast<double>(detections) / static_cast<double>(scans.size()),
      span_s, source.c_str(),
      opt.rate_hz > 0 ? (std::to_string(opt.rate_hz) + " Hz").c_str() : "dataset timing",
      cpuModel().c_str(), sysconf(_SC_NPROCESSORS_ONLN), load_start.c_str());
  printReport(runs);

  bool all_ok = !runs.empty();
  for (const RunResult& r : runs) all_ok = all_ok && r.ok;
  if (!opt.json_out.empty()) {
    Json j;
    j["bench"] = kName;
    j["source_commit"] = sourceCommit();
    j["machine"] = {{"cpu", cpuModel()},
                    {"cores", sysconf(_SC_NPROCESSORS_ONLN)},
                    {"load_average_start", load_start}};
    j["config"] = {
        {"source", source},
        {"dataset", opt.dataset},
        {"sequence", opt.sequence},
        {"scenario", opt.source == "sim" ? opt.scenario : ""},
        {"sensors", opt.source == "sim" ? opt.sensors : "paper (synthetic)"},
        {"synthetic_detections_per_cycle",
         opt.source == "synthetic" ? Json(opt.detections_per_cycle) : Json()},
        {"synthetic_moving_targets", opt.source == "synthetic" ? Json(opt.moving_targets) : Json()},
        {"scans", scans.size()},
        {"detections_per_scan",
         static_cast<double>(detections) / static_cast<double>(scans.size())},
        {"rate_hz", opt.rate_hz},
        {"duration_s", opt.duration_s},
        {"warmup_s", opt.warmup_s},
        {"occupancy_rate_hz", opt.occupancy_rate_hz},
        {"grid_rate_hz", opt.grid_rate_hz ? Json(*opt.grid_rate_hz) : Json()},
        {"grid_reader", opt.grid_reader},
        {"domain", domain}};
    Json arr = Json::array();
    for (const RunResult& r : runs) arr.push_back(toJson(r));
    j["runs"] = arr;
    j["ok"] = all_ok;
    std::ofstream out(opt.json_out);
    out << j.dump(2) << "\n";
    if (!out) return fail("--json: cannot write '" + opt.json_out + "'");
  }
  if (temp_work && !opt.keep_work_dir && all_ok) {
    std::error_code ec;
    fs::remove_all(work, ec);
  } else {
    std::fprintf(stderr, "%s: logs and node timing in %s\n", kName, work.c_str());
  }
  return all_ok ? 0 : 1;
}
