// scripts/pipeline.sh end to end on a short simulated crossing car: every output exists and is
// well-formed (metrics.json schema, PNGs decode, the .bt loads), and the metrics that came over DDS
// equal the in-process dogm_eval run on the same data within 0.05.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/process.hpp"
#include "../dds/dds_test_util.hpp"
#include "rdogm/render/render.hpp"

namespace fs = std::filesystem;

namespace {

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

void expectFraction(const nlohmann::json& v, const std::string& what) {
  ASSERT_TRUE(v.is_number()) << what;
  EXPECT_GE(v.get<double>(), 0.0) << what;
  EXPECT_LE(v.get<double>(), 1.0) << what;
}

TEST(Pipeline, CrossingCarOverDdsWritesEveryOutputAndMatchesInProcess) {
  const fs::path dir = rdogm::test::makeTempDir("rdogm_pipeline");
  const std::string bin = RDOGM_BIN_DIR;
  const fs::path ds = dir / "ds", out = dir / "out", eval_out = dir / "eval";
  ASSERT_EQ(std::system((bin +
                         "/dogm_sim --scenario crossing_vehicle --sensors paper "
                         "--out " +
                         ds.string() + " 2>/dev/null")
                            .c_str()),
            0);
  // Already inside the test's loopback-only namespace (scripts/test.sh): no second one.
  const std::string cmd = "RDOGM_NO_NETNS=1 RDOGM_BIN=" + bin + " bash " + RDOGM_SOURCE_DIR +
                          "/scripts/pipeline.sh --dataset " + ds.string() +
                          " --sequence sequence_1 --out " + out.string() + " --domain " +
                          std::to_string(rdogm::test::testDomain()) + " > " +
                          (dir / "pipeline.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << rdogm::test::readFile(dir / "pipeline.log");

  for (const char* f : {"metrics.json", "report.md", "objects.csv", "static_map.bt"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  // No cycle time comes over DDS: the report has no cycle column (dogm_node logs it instead).
  const std::string report = rdogm::test::readFile(out / "report.md");
  EXPECT_EQ(report.find("cycle median (ms)"), std::string::npos) << report;
  EXPECT_NE(report.find("| run | mode | sequences | frames |"), std::string::npos) << report;
  const nlohmann::json m = readJson(out / "metrics.json");
  EXPECT_EQ(m["mode"], "radar_centric");
  EXPECT_EQ(m["sequences"], nlohmann::json::array({"sequence_1"}));
  for (const char* k : {"dx_m", "dv_mps", "recall", "precision", "mean_particles"}) {
    EXPECT_TRUE(m["table1"].contains(k)) << k;
  }
  expectFraction(m["table1"]["recall"], "recall");
  expectFraction(m["table1"]["precision"], "precision");
  ASSERT_EQ(m["table2"]["ap"].size(), 5u);
  for (const char* c : {"car", "large_vehicle", "two_wheeler", "pedestrian", "pedestrian_group"}) {
    expectFraction(m["table2"]["ap"][c], std::string("ap ") + c);
    expectFraction(m["table2"]["recall"][c], std::string("recall ") + c);
    expectFraction(m["table2"]["precision"][c], std::string("precision ") + c);
  }
  expectFraction(m["table2"]["recall"]["all"], "recall all");
  for (const char* k :
       {"nonfinite", "unknown_sensor", "empty_scan", "time_backwards", "decimated"}) {
    EXPECT_TRUE(m["input"]["skipped"].contains(k)) << k;
  }
  EXPECT_GT(m["input"]["scans"].get<int>(), 500);
  EXPECT_EQ(m["frames"].get<int>(), m["input"]["scans"].get<int>());

  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(out / "frames")) {
    const rdogm::render::Image img = rdogm::render::readPng(e.path().string());
    EXPECT_GT(img.width, 100);
    EXPECT_GT(img.height, 100);
    ++pngs;
  }
  EXPECT_GE(pngs, 10u);

  // The animated overview: a GIF with one image per PNG frame.
  const std::string gif = rdogm::test::readFile(out / "overview.gif");
  ASSERT_GT(gif.size(), 10000u);
  EXPECT_EQ(gif.substr(0, 6), "GIF89a");
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 " +
      (out / "overview.gif").string() + " > " + (dir / "probe.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(probe.c_str()), 0) << rdogm::test::readFile(dir / "probe.txt");
  EXPECT_EQ(std::stoul(rdogm::test::readFile(dir / "probe.txt")), pngs);

  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary((out / "static_map.bt").string()));
  EXPECT_GT(tree.size(), 100u) << "the static walls and parked cars should be in the map";

  // The same data in-process.
  ASSERT_EQ(std::system((bin + "/dogm_eval --dataset " + ds.string() + " --out " +
                         eval_out.string() + " 2>/dev/null")
                            .c_str()),
            0);
  const nlohmann::json e = readJson(eval_out / "metrics.json");
  const double recall = m["table1"]["recall"].get<double>();
  std::printf(
      "[ metrics  ] over DDS: recall %.3f precision %.3f; in-process: recall %.3f "
      "precision %.3f\n",
      recall, m["table1"]["precision"].get<double>(), e["table1"]["recall"].get<double>(),
      e["table1"]["precision"].get<double>());
  EXPECT_NEAR(recall, e["table1"]["recall"].get<double>(), 0.05);
  EXPECT_NEAR(m["table1"]["precision"].get<double>(), e["table1"]["precision"].get<double>(), 0.05);
  // Seed 1 in-process, shipped configs: recall 0.97, precision 0.93 (three seeds 0.96 / 0.93;
  // single seeds move by a few points, docs/evaluation.md).
  EXPECT_GE(recall, 0.90) << "recall of the crossing car over DDS";
  EXPECT_GE(m["table1"]["precision"].get<double>(), 0.85)
      << "precision of the crossing car over DDS";
  fs::remove_all(dir);
}

}  // namespace
