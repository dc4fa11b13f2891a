// Cross-vendor ROS 2 interop, end to end, as separate processes: a Cyclone DDS publisher (the ROS 2
// radar driver and localisation stand-in) plays a simulated crossing-vehicle sequence as
// sensor_msgs/PointCloud2 (or radar_msgs/RadarScan) + nav_msgs/Odometry; dogm_bridge --ros2-input
// and dogm_node run on Fast DDS over loopback UDP; a Cyclone subscriber (the ROS 2 tool stand-in)
// receives nav_msgs/OccupancyGrid on rt/dogm/occupancy, visualization_msgs/MarkerArray on
// rt/dogm/markers and octomap_msgs/Octomap on rt/static_map/octomap (static_map_exporter runs
// too). Checked: the grids are in `odom`, the cells at the true car position (objects_gt.csv) are
// occupied, most of the grid is not; every marker array starts with DELETEALL and boxes appear
// near the true car; the octomap is binary with data; the bridge converted nearly every scan
// without refusals or drops.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/objects_gt.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

namespace fs = std::filesystem;

#ifndef RDOGM_TEST_WITH_EXPORTER
#define RDOGM_TEST_WITH_EXPORTER 0
#endif

namespace {

constexpr bool kWithExporter = RDOGM_TEST_WITH_EXPORTER != 0;

// Cyclone pinned to loopback, unicast discovery of 127.0.0.1 (participant indices 0..20).
const char* kCycloneUri =
    "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "</General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/>"
    "</Peers></Discovery></Domain></CycloneDDS>";

int baseDomain() {
  const char* env = std::getenv("RDOGM_TEST_DOMAIN");
  return env != nullptr ? std::atoi(env) : 50;
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& out, const fs::path& err,
            bool cyclone) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (cyclone) setenv("CYCLONEDDS_URI", kCycloneUri, 1);
    if (!freopen(out.c_str(), "w", stdout) || !freopen(err.c_str(), "w", stderr)) _exit(126);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

/// Waits for `pid` up to `timeout`; kills it after that. Returns the exit code (-1: killed).
int waitExit(pid_t pid, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// "name N" counter from the bridge's final line.
long counter(const std::string& line, const std::string& name) {
  const auto at = line.find(" " + name + " ");
  if (at == std::string::npos) return -1;
  return std::atol(line.c_str() + at + name.size() + 2);
}

struct Grid {
  std::int64_t stamp_us = 0;
  std::string frame_id;
  double resolution = 0, origin_x = 0, origin_y = 0;
  int width = 0, height = 0;
  std::vector<std::int8_t> data;
};

std::vector<Grid> readGrids(const fs::path& dir) {
  std::vector<Grid> grids;
  std::ifstream index(dir / "occupancy.txt");
  int n;
  long sec;
  unsigned long nsec;
  Grid g;
  while (index >> n >> sec >> nsec >> g.frame_id >> g.resolution >> g.width >> g.height >>
         g.origin_x >> g.origin_y) {
    g.stamp_us = sec * 1000000 + static_cast<long>(nsec / 1000);
    std::ifstream bin(dir / ("occupancy_" + std::to_string(n) + ".bin"), std::ios::binary);
    g.data.assign(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), 0);
    bin.read(reinterpret_cast<char*>(g.data.data()), static_cast<std::streamsize>(g.data.size()));
    if (bin.gcount() == static_cast<std::streamsize>(g.data.size())) grids.push_back(g);
  }
  return grids;
}

/// Largest occupancy value of the cells whose centres lie within radius_m of (x, y); -2 if none.
int maxOccupancyNear(const Grid& g, double x, double y, double radius_m) {
  int best = -2;
  for (int row = 0; row < g.height; ++row) {
    for (int col = 0; col < g.width; ++col) {
      const double cx = g.origin_x + (col + 0.5) * g.resolution;
      const double cy = g.origin_y + (row + 0.5) * g.resolution;
      if (std::hypot(cx - x, cy - y) <= radius_m) {
        best =
            std::max(best, static_cast<int>(g.data[static_cast<std::size_t>(row) * g.width + col]));
      }
    }
  }
  return best;
}

class CycloneRos2Pipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string tmpl = (fs::temp_directory_path() / "rdogm_ros2_XXXXXX").string();
    dir_ = fs::path(mkdtemp(tmpl.data()));
    const std::string cmd = std::string(RDOGM_BIN_DIR) +
                            "/dogm_sim --scenario crossing_vehicle --sensors paper --duration 6 "
                            "--out " +
                            (dir_ / "ds").string() + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    // The paper's sensor set, as config/sensors.yaml would list it, keyed by frame_id.
    const auto ds = rdogm::radarscenes::Dataset::open((dir_ / "ds").string());
    std::ofstream y(dir_ / "sensors.yaml");
    y.precision(17);
    y << "range_rate: raw\nsensors:\n";
    for (const auto& s : ds.sensors()) {
      y << "  radar_" << s.id << ": {id: " << s.id << ", x_m: " << s.x_m << ", y_m: " << s.y_m
        << ", yaw_rad: " << s.yaw_rad << ", fov_half_rad: " << s.fov_half_rad
        << ", min_range_m: " << s.min_range_m << ", max_range_m: " << s.max_range_m
        << ", range_std_m: " << s.range_std_m << ", azimuth_std_rad: " << s.azimuth_std_rad
        << ", range_rate_std_mps: " << s.range_rate_std_mps << "}\n";
    }
    auto reader = rdogm::radarscenes::SequenceReader::open(ds, "sequence_1");
    num_scans_ = reader.scanTimestamps().size();
    rdogm::radarscenes::ScanRecord rec;
    while (reader.next(rec)) scans_[rec.scan.timestamp_us] = rec.scan;
    gt_ =
        rdogm::radarscenes::readObjectsGt((dir_ / "ds" / "sequence_1" / "objects_gt.csv").string());
  }
  static void TearDownTestSuite() {
    if (keep_ || std::getenv("RDOGM_KEEP_TEST_DIRS") != nullptr) {
      std::printf("logs and grids kept in %s\n", dir_.c_str());
    } else {
      fs::remove_all(dir_);
    }
  }
  void TearDown() override {
    if (HasFailure()) keep_ = true;
  }

  /// Runs the whole pipeline with `mode` (points | returns) input on `domain`.
  void runPipeline(const std::string& mode, int domain) {
    const fs::path run = dir_ / mode;
    fs::create_directories(run);
    const std::string bin = RDOGM_BIN_DIR, tests = RDOGM_TEST_BIN_DIR;
    const std::string d = std::to_string(domain);
    const std::string profiles = std::string(RDOGM_CONFIG_DIR) + "/dds/loopback_udp.xml";
    const pid_t sub = spawn({tests + "/cyclone_ros2_subscriber", d, "120", run.string()},
                            run / "sub.out", run / "sub.err", true);
    const pid_t node = spawn({bin + "/dogm_node", "--domain", d, "--profiles", profiles},
                             run / "node.out", run / "node.err", false);
    const pid_t exporter =
        !kWithExporter ? 1
                       : spawn({bin + "/static_map_exporter", "--out", (run / "static.bt").string(),
                                "--domain", d, "--profiles", profiles},
                               run / "exporter.out", run / "exporter.err", false);
    const pid_t bridge =
        spawn({bin + "/dogm_bridge", "--ros2-input", "--inputs", mode, "--sensors",
               (dir_ / "sensors.yaml").string(), "--domain", d, "--profiles", profiles},
              run / "bridge.out", run / "bridge.err", false);
    const pid_t pub = spawn({tests + "/cyclone_radar_publisher", d, (dir_ / "ds").string(),
                             "sequence_1", mode, kPlayRate},
                            run / "pub.out", run / "pub.err", true);
    ASSERT_GT(sub, 0);
    ASSERT_GT(node, 0);
    ASSERT_GT(bridge, 0);
    ASSERT_GT(exporter, 0);
    ASSERT_GT(pub, 0);
    const int pub_rc = waitExit(pub, std::chrono::seconds(90));
    // Let dogm_node work off what the bridge queued and publish its last occupancy views.
    std::this_thread::sleep_for(std::chrono::seconds(3));
    kill(bridge, SIGTERM);
    const int bridge_rc = waitExit(bridge, std::chrono::seconds(15));
    std::this_thread::sleep_for(std::chrono::seconds(1));
    kill(node, SIGTERM);
    const int node_rc = waitExit(node, std::chrono::seconds(15));
    int exporter_rc = 0;
    if (kWithExporter) {
      kill(exporter, SIGTERM);  // it publishes its map once more at shutdown
      exporter_rc = waitExit(exporter, std::chrono::seconds(15));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    kill(sub, SIGTERM);
    const int sub_rc = waitExit(sub, std::chrono::seconds(10));
    ASSERT_EQ(pub_rc, 0) << slurp(run / "pub.err");
    EXPECT_EQ(bridge_rc, 0) << slurp(run / "bridge.err");
    EXPECT_EQ(node_rc, 0) << slurp(run / "node.err");
    EXPECT_EQ(exporter_rc, 0) << slurp(run / "exporter.err");
    ASSERT_EQ(sub_rc, 0) << "no OccupancyGrid reached the Cyclone subscriber\n"
                         << slurp(run / "sub.err") << slurp(run / "bridge.err");

    // The bridge: nearly every scan converted, none refused, none of unknown frame.
    const std::string log = slurp(run / "bridge.err");
    const auto done = log.rfind("ros2-input done: ");
    ASSERT_NE(done, std::string::npos) << log;
    const std::string totals = log.substr(done);
    const long received = counter(totals, mode == "points" ? "clouds" : "returns");
    const long published = counter(totals, "published");
    std::printf("%s: %zu scans in the sequence; bridge: %s", mode.c_str(), num_scans_,
                totals.c_str());
    EXPECT_GE(received, static_cast<long>(0.95 * static_cast<double>(num_scans_))) << totals;
    EXPECT_GE(published, static_cast<long>(0.9 * static_cast<double>(num_scans_))) << totals;
    EXPECT_EQ(counter(totals, "refused"), 0) << totals;
    EXPECT_EQ(counter(totals, "unknown_frame"), 0) << totals;
    EXPECT_GT(counter(totals, "odometry"), 300) << totals;

    // The grids: in odom, the car's cells occupied once the filter has seen it for a while.
    const std::vector<Grid> grids = readGrids(run);
    ASSERT_GE(grids.size(), 3u) << slurp(run / "node.err");
    const std::int64_t t_first = gt_.front().timestamp_us;
    int checked = 0, occupied = 0;
    for (const Grid& g : grids) {
      EXPECT_EQ(g.frame_id, "odom");
      EXPECT_GT(g.width, 0);
      // The car enters the radars' coverage about 3 s into the sequence (the same in replay mode).
      if (g.stamp_us < t_first + kCarVisibleAfterUs) continue;
      const rdogm::radarscenes::GtObject* car = carAt(g.stamp_us);
      ASSERT_NE(car, nullptr);
      const int near = maxOccupancyNear(g, car->x_seq_m, car->y_seq_m, 1.5);
      std::size_t high = 0;
      for (std::int8_t v : g.data) high += v >= 50 ? 1 : 0;
      const double high_fraction = static_cast<double>(high) / static_cast<double>(g.data.size());
      std::printf(
          "%s: grid at %.3f s: car at (%.2f, %.2f): max occupancy within 1.5 m %d; "
          "%.2f %% of all cells >= 50\n",
          mode.c_str(), (g.stamp_us - t_first) * 1e-6, car->x_seq_m, car->y_seq_m, near,
          100.0 * high_fraction);
      ++checked;
      occupied += near >= kOccupiedValue ? 1 : 0;
      EXPECT_LT(high_fraction, 0.05) << "the grid is not mostly occupied";
    }
    ASSERT_GE(checked, 2);
    EXPECT_GE(occupied, checked - 1) << "car cells occupied in too few grids";
    checkMarkers(run, mode);
    if (kWithExporter) {
      checkOctomap(run);
    } else {
      std::printf("static_map_exporter not in this build: Octomap not checked\n");
    }
  }

  /// Ground-truth car at the stamp (closest row).
  const rdogm::radarscenes::GtObject* carAt(std::int64_t t_us) const {
    const rdogm::radarscenes::GtObject* car = nullptr;
    for (const auto& o : gt_) {
      if (o.label_id != 0) continue;
      if (car == nullptr ||
          std::llabs(o.timestamp_us - t_us) < std::llabs(car->timestamp_us - t_us)) {
        car = &o;
      }
    }
    return car;
  }

  /// markers.txt: "sec nanosec count first_action" then " type:action:ns:x:y:sx:sy" per marker.
  void checkMarkers(const fs::path& run, const std::string& mode) const {
    std::ifstream in(run / "markers.txt");
    std::string line;
    int arrays = 0, late = 0, late_with_car_box = 0;
    std::size_t boxes_total = 0;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      long sec;
      unsigned long nsec;
      unsigned count;
      int first_action;
      ls >> sec >> nsec >> count >> first_action;
      ++arrays;
      ASSERT_GE(count, 1u) << line;
      EXPECT_EQ(first_action, 3) << "not DELETEALL first: " << line;
      const std::int64_t t = sec * 1000000 + static_cast<long>(nsec / 1000);
      const auto* car = carAt(t);
      ASSERT_NE(car, nullptr);
      std::string item;
      int near_boxes = 0;
      while (ls >> item) {
        int type, action;
        char ns[64];
        double x, y, sx, sy;
        if (std::sscanf(item.c_str(), "%d:%d:%63[^:]:%lf:%lf:%lf:%lf", &type, &action, ns, &x, &y,
                        &sx, &sy) != 7) {
          ADD_FAILURE() << "bad marker " << item;
          continue;
        }
        if (type == 1 && action == 0 && std::string(ns) == "objects") {
          ++boxes_total;
          if (std::hypot(x - car->x_seq_m, y - car->y_seq_m) <= kBoxGate_m) ++near_boxes;
        }
      }
      if (t >= gt_.front().timestamp_us + kCarVisibleAfterUs) {
        ++late;
        late_with_car_box += near_boxes == 1 ? 1 : 0;
      }
    }
    std::printf(
        "%s: %d marker arrays, %zu boxes; after %.1f s %d of %d arrays have one box within "
        "%.1f m of the true car\n",
        mode.c_str(), arrays, boxes_total, kCarVisibleAfterUs * 1e-6, late_with_car_box, late,
        kBoxGate_m);
    EXPECT_GE(arrays, 10) << "too few MarkerArrays reached the Cyclone subscriber";
    EXPECT_GE(late_with_car_box, late / 5)
        << "too few MarkerArrays with exactly one box near the true car";
    EXPECT_GE(late_with_car_box, 1) << "no MarkerArray had a box near the true car";
  }

  /// octomap.txt: "sec nanosec frame_id binary id resolution bytes" per message.
  void checkOctomap(const fs::path& run) const {
    std::ifstream in(run / "octomap.txt");
    long sec;
    unsigned long nsec;
    std::string frame, id;
    int binary;
    double resolution;
    std::size_t bytes;
    int maps = 0;
    std::size_t last_bytes = 0;
    while (in >> sec >> nsec >> frame >> binary >> id >> resolution >> bytes) {
      ++maps;
      EXPECT_EQ(frame, "odom");
      EXPECT_EQ(binary, 1);
      EXPECT_EQ(id, "OcTree");
      EXPECT_GT(resolution, 0.0);
      last_bytes = bytes;
    }
    std::printf("octomap: %d messages, last %zu bytes\n", maps, last_bytes);
    EXPECT_GE(maps, 1) << "no Octomap reached the Cyclone subscriber";
    EXPECT_GT(last_bytes, 0u) << "the Octomap has no binary data";
  }

  static constexpr int kOccupiedValue = 65;
  // Half real time: on the shared 2-core machine six processes (and the 2 MB grid stream to the
  // exporter) make dogm_node slower than the 95 scans/s of five radars; the bridge would then
  // drop scans as too old, which is right for a live system but not what this test is about.
  // RDOGM_TEST_PLAY_RATE overrides it (scripts/test.sh: 0.2 for the sanitizer build, whose
  // processes are several times slower).
  static inline const std::string kPlayRate =
      std::getenv("RDOGM_TEST_PLAY_RATE") != nullptr ? std::getenv("RDOGM_TEST_PLAY_RATE") : "0.5";
  static constexpr double kBoxGate_m = 2.5;
  static constexpr std::int64_t kCarVisibleAfterUs = 3500000;
  static inline fs::path dir_;
  static inline bool keep_ = false;
  static inline std::size_t num_scans_ = 0;
  static inline std::vector<rdogm::radarscenes::GtObject> gt_;
  static inline std::map<std::int64_t, rdogm::RadarScanData> scans_;
};

TEST_F(CycloneRos2Pipeline, PointCloud2AndOdometryInOccupancyGridWithTheCarOccupiedOut) {
  runPipeline("points", baseDomain());
}

TEST_F(CycloneRos2Pipeline, RadarMsgsRadarScanAndOdometryInOccupancyGridWithTheCarOccupiedOut) {
  runPipeline("returns", baseDomain() + 1);
}

}  // namespace

namespace {

// The bridge alone, its output read by Fast DDS: every PointCloud2 becomes a RadarScan equal to
// what the dataset reader delivers for that scan: mounting, interpolated ego state, vehicle-frame
// positions and the ego-compensated range rate the bridge computed from the raw one.
TEST_F(CycloneRos2Pipeline, BridgeScansFromPointCloud2EqualTheDatasetScans) {
  const int domain = baseDomain() + 2;
  const fs::path run = dir_ / "bridge_only";
  fs::create_directories(run);
  const std::string d = std::to_string(domain);
  const std::string profiles = std::string(RDOGM_CONFIG_DIR) + "/dds/loopback_udp.xml";
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "ros2_bridge_test_reader";
  o.profiles_file = profiles;
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::RadarScanPubSubType> reader(
      participant, rdogm::dds::topics::kRadarScan, rdogm::dds::topics::radarScanLosslessQos());
  const pid_t bridge =
      spawn({std::string(RDOGM_BIN_DIR) + "/dogm_bridge", "--ros2-input", "--inputs", "points",
             "--sensors", (dir_ / "sensors.yaml").string(), "--domain", d, "--profiles", profiles},
            run / "bridge.out", run / "bridge.err", false);
  const pid_t pub = spawn({std::string(RDOGM_TEST_BIN_DIR) + "/cyclone_radar_publisher", d,
                           (dir_ / "ds").string(), "sequence_1", "points", "1.0"},
                          run / "pub.out", run / "pub.err", true);
  ASSERT_GT(bridge, 0);
  ASSERT_GT(pub, 0);
  std::size_t got = 0, compared_detections = 0;
  double max_dxy = 0, max_dvr = 0, max_dvrc = 0, max_dego = 0;
  rdogm_msgs::msg::RadarScan msg;
  while (got < num_scans_ && reader.takeWait(msg, std::chrono::seconds(45))) {
    rdogm::RadarScanData s;
    ASSERT_EQ(rdogm::convert::fromMsg(msg, s), "");
    ++got;
    const auto it = scans_.find(s.timestamp_us);
    ASSERT_NE(it, scans_.end()) << "scan at " << s.timestamp_us << " not in the dataset";
    const rdogm::RadarScanData& e = it->second;
    ASSERT_EQ(s.sensor.id, e.sensor.id);
    EXPECT_NEAR(s.sensor.x_m, e.sensor.x_m, 1e-12);
    EXPECT_NEAR(s.sensor.yaw_rad, e.sensor.yaw_rad, 1e-12);
    ASSERT_EQ(s.detections.size(), e.detections.size());
    max_dego =
        std::max({max_dego, std::abs(s.ego.x_m - e.ego.x_m), std::abs(s.ego.y_m - e.ego.y_m),
                  std::abs(s.ego.yaw_rad - e.ego.yaw_rad), std::abs(s.ego.vx_mps - e.ego.vx_mps),
                  std::abs(s.ego.yaw_rate_rps - e.ego.yaw_rate_rps)});
    for (std::size_t k = 0; k < s.detections.size(); ++k) {
      const auto& a = s.detections[k];
      const auto& b = e.detections[k];
      max_dxy = std::max({max_dxy, std::abs(a.x_m - b.x_m), std::abs(a.y_m - b.y_m)});
      max_dvr = std::max(max_dvr, std::abs(a.range_rate_mps - b.range_rate_mps));
      max_dvrc =
          std::max(max_dvrc, std::abs(a.range_rate_compensated_mps - b.range_rate_compensated_mps));
      ++compared_detections;
    }
  }
  const int pub_rc = waitExit(pub, std::chrono::seconds(30));
  kill(bridge, SIGTERM);
  const int bridge_rc = waitExit(bridge, std::chrono::seconds(15));
  EXPECT_EQ(pub_rc, 0) << slurp(run / "pub.err");
  EXPECT_EQ(bridge_rc, 0) << slurp(run / "bridge.err");
  std::printf(
      "bridge only: %zu of %zu scans, %zu detections; max |d xy| %.2e m, |d vr| %.2e m/s, "
      "|d vr_compensated| %.2e m/s, |d ego| %.2e\n",
      got, num_scans_, compared_detections, max_dxy, max_dvr, max_dvrc, max_dego);
  // Best-effort input over loopback: allow a few lost clouds, nothing else.
  EXPECT_GE(got, num_scans_ - num_scans_ / 50) << slurp(run / "bridge.err");
  EXPECT_LT(max_dxy, 1e-4);   // float32 points on the wire, 100 m ranges
  EXPECT_LT(max_dvr, 1e-5);   // float32 range rate
  EXPECT_LT(max_dvrc, 1e-4);  // recomputed from odometry vs. the stored value
  EXPECT_LT(max_dego, 1e-9);  // same interpolation of the same odometry rows
}

}  // namespace
