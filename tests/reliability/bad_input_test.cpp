// Bad input at the process level: wrong-typed and malformed YAML for every --config,
// unknown command-line options for every executable, a truncated radar_data.h5 / scenes.json for
// dogm_eval. Contract (docs/interfaces.md): exit code 2, exactly one stderr line naming the problem
// (the key or the file), nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/process.hpp"

namespace fs = std::filesystem;

namespace {

struct ProcResult {
  int exit_code = -1;
  std::string err;
};

std::string bin(const std::string& name) { return std::string(RDOGM_BIN_DIR) + "/" + name; }

std::string domainArg() {
  const char* d = std::getenv("RDOGM_TEST_DOMAIN");
  return d ? d : "60";
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = rdogm::test::makeTempDir("rdogm_bad_input"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  ProcResult run(std::vector<std::string> args) {
    const fs::path log = dir_ / ("run_" + std::to_string(runs_++) + ".log");
    args[0] = bin(args[0]);
    const pid_t pid = rdogm::test::spawnProcess(args, log);
    ProcResult r;
    r.exit_code = rdogm::test::waitProcess(pid, std::chrono::seconds(60));
    r.err = rdogm::test::readFile(log);
    fs::remove(log);
    return r;
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  /// Files in the temp dir other than the given inputs.
  std::vector<std::string> strayFiles(const std::vector<fs::path>& inputs) const {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      if (std::find(inputs.begin(), inputs.end(), e.path()) == inputs.end() &&
          e.path().string().find("/dataset") == std::string::npos) {
        out.push_back(e.path().string());
      }
    }
    return out;
  }

  /// A small simulated dataset (2 s of the crossing vehicle) under dir_/dataset.
  fs::path dataset() {
    const fs::path ds = dir_ / "dataset";
    const ProcResult r = run(
        {"dogm_sim", "--scenario", "crossing_vehicle", "--duration", "2", "--out", ds.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return ds;
  }

  static void expectRefused(const ProcResult& r, const std::string& exe, const std::string& needle,
                            const std::string& what) {
    EXPECT_EQ(r.exit_code, 2) << what << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": " << r.err;
    EXPECT_EQ(r.err.rfind(exe + ": ", 0), 0u) << what << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos)
        << what << " should name '" << needle << "': " << r.err;
  }

  fs::path dir_;
  int runs_ = 0;
};

TEST_F(BadInput, WrongTypedYamlValueExits2NamingFileAndKeyAndWritesNothing) {
  const fs::path node_cfg = write("dogm_wt.yaml", "grid: {size_m: [100, 200]}\n");
  const fs::path node_str = write("dogm_str.yaml", "grid:\n  resolution_m: fine\n");
  const fs::path map_cfg = write("map_wt.yaml", "map: {resolution_m: {a: 1}}\n");
  const fs::path map_str = write("map_str.yaml", "classify:\n  static_min_prob: high\n");
  const fs::path sim_cfg = write("sim_wt.yaml", "scenario: urban\nduration_s: abc\n");
  const std::vector<fs::path> inputs{node_cfg, node_str, map_cfg, map_str, sim_cfg};
  const std::string bt = (dir_ / "map.bt").string(), out = (dir_ / "sim_out").string();

  expectRefused(run({"dogm_node", "--config", node_cfg.string(), "--domain", domainArg()}),
                "dogm_node", "grid.size_m", "dogm_node list for a number");
  expectRefused(run({"dogm_node", "--config", node_str.string(), "--domain", domainArg()}),
                "dogm_node", "grid.resolution_m", "dogm_node string for a number");
  expectRefused(run({"static_map_exporter", "--config", map_cfg.string(), "--out", bt, "--domain",
                     domainArg()}),
                "static_map_exporter", "map.resolution_m", "exporter map for a number");
  expectRefused(run({"static_map_exporter", "--config", map_str.string(), "--out", bt, "--domain",
                     domainArg()}),
                "static_map_exporter", "classify.static_min_prob", "exporter string for a number");
  expectRefused(
      run({"dogm_sim", "--scenario", "urban", "--config", sim_cfg.string(), "--out", out}),
      "dogm_sim", "duration_s", "dogm_sim string for a number");
  // The line names the file as well as the key.
  for (const fs::path& f : {node_cfg, map_cfg}) {
    const std::string exe = f == node_cfg ? "dogm_node" : "static_map_exporter";
    std::vector<std::string> args{exe, "--config", f.string(), "--domain", domainArg()};
    if (f == map_cfg) args.insert(args.end(), {"--out", bt});
    expectRefused(run(args), exe, f.string(), exe + " wrong type names the file");
  }
  expectRefused(
      run({"dogm_sim", "--scenario", "urban", "--config", sim_cfg.string(), "--out", out}),
      "dogm_sim", sim_cfg.string(), "dogm_sim wrong type names the file");
  EXPECT_EQ(strayFiles(inputs), std::vector<std::string>{});
}

TEST_F(BadInput, MalformedYamlExits2NamingTheFileAndWritesNothing) {
  const fs::path cfg = write("broken.yaml", "grid: {size_m: 100\n  bad: : ]\n");
  const fs::path tabs = write("tabs.yaml", "map:\n\t resolution_m: [0.2,\n");
  const std::vector<fs::path> inputs{cfg, tabs};
  const std::string bt = (dir_ / "map.bt").string(), out = (dir_ / "sim_out").string();
  for (const fs::path& f : inputs) {
    expectRefused(run({"dogm_node", "--config", f.string(), "--domain", domainArg()}), "dogm_node",
                  f.string(), "dogm_node " + f.filename().string());
    expectRefused(
        run({"static_map_exporter", "--config", f.string(), "--out", bt, "--domain", domainArg()}),
        "static_map_exporter", f.string(), "exporter " + f.filename().string());
    expectRefused(run({"dogm_sim", "--scenario", "urban", "--config", f.string(), "--out", out}),
                  "dogm_sim", f.string(), "dogm_sim " + f.filename().string());
  }
  EXPECT_EQ(strayFiles(inputs), std::vector<std::string>{});
}

TEST_F(BadInput, UnknownOptionExits2WithOneLineForEveryExecutable) {
  const fs::path ds = dataset();
  const std::string d = domainArg(), bt = (dir_ / "map.bt").string();
  const std::string out = (dir_ / "out").string();
  const std::vector<std::vector<std::string>> cmds{
      {"dogm_sim", "--scenario", "urban", "--out", out, "--no-such-option"},
      {"dogm_bridge", "--dataset", ds.string(), "--sequence", "sequence_1", "--domain", d,
       "--no-such-option"},
      {"dogm_node", "--domain", d, "--no-such-option"},
      {"static_map_exporter", "--out", bt, "--domain", d, "--no-such-option"},
      {"dogm_eval", "--dataset", ds.string(), "--out", out, "--no-such-option"},
      {"dogm_recorder", "--dataset", ds.string(), "--sequence", "sequence_1", "--out", out,
       "--domain", d, "--no-such-option"},
      {"dogm_convert", "--nuscenes", ds.string(), "--scene", "scene-0001", "--out", out,
       "--no-such-option"},
  };
  for (const auto& c : cmds) {
    expectRefused(run(c), c[0], "--no-such-option", c[0]);
  }
  // A value where a number belongs is refused the same way.
  expectRefused(run({"dogm_node", "--domain", "seven"}), "dogm_node", "--domain", "--domain seven");
  EXPECT_EQ(strayFiles({}), std::vector<std::string>{});
}

TEST_F(BadInput, EvalOnTruncatedOrMalformedSequenceFilesExits2WithoutMetrics) {
  const fs::path ds = dataset();
  const fs::path h5 = ds / "sequence_1" / "radar_data.h5";
  const fs::path scenes = ds / "sequence_1" / "scenes.json";
  ASSERT_GT(fs::file_size(h5), 10000u);
  const std::string h5_bytes = rdogm::test::readFile(h5);
  const std::string scenes_text = rdogm::test::readFile(scenes);
  const fs::path out = dir_ / "eval";
  auto eval = [&] {
    return run({"dogm_eval", "--dataset", ds.string(), "--sequence", "sequence_1", "--out",
                out.string(), "--quiet"});
  };
  // Sanity: the intact dataset is scored.
  ASSERT_EQ(eval().exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "metrics.json"));
  fs::remove_all(out);

  for (const std::size_t keep : {h5_bytes.size() / 2, std::size_t{100}, std::size_t{0}}) {
    std::ofstream(h5, std::ios::binary | std::ios::trunc).write(h5_bytes.data(), keep);
    expectRefused(eval(), "dogm_eval", "radar_data.h5", "h5 cut to " + std::to_string(keep));
    EXPECT_FALSE(fs::exists(out / "metrics.json")) << keep;
  }
  std::ofstream(h5, std::ios::binary | std::ios::trunc).write(h5_bytes.data(), h5_bytes.size());
  std::ofstream(scenes, std::ios::trunc) << scenes_text.substr(0, scenes_text.size() / 2);
  expectRefused(eval(), "dogm_eval", "scenes.json", "scenes.json cut in half");
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
}

}  // namespace
