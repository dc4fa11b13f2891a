// objects.csv / objects_gt.csv readers and writer; ground truth windows from point labels; the
// RadarGNN box rule.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "rdogm/eval/gt_window.hpp"
#include "rdogm/eval/objects_csv.hpp"

namespace rdogm::eval {
namespace {

constexpr double kTol = 1e-9;
const std::string kHeader = kObjectsCsvHeader;

std::vector<ObjectRow> parse(const std::string& text) {
  std::istringstream in(text);
  return parseObjectsCsv(in, "objects.csv");
}

// Returns the CsvError's message, or "" when parsing succeeded.
std::string parseError(const std::string& text) {
  try {
    parse(text);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectsCsv, ParsesAValidFile) {
  const auto rows = parse(kHeader +
                          "\nsequence_1,1000,7,1.5,-2.25,8.0,0.0,4.5,1.8,0.1,car,0.9\n"
                          "\r\nsequence_2,2000,8,0,0,0,0,0.5,0.5,-1e-3,pedestrian_group,1\r\n");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].sequence, "sequence_1");
  EXPECT_EQ(rows[0].timestamp_us, 1000);
  EXPECT_EQ(rows[0].object.id, 7u);
  EXPECT_NEAR(rows[0].object.y_m, -2.25, kTol);
  EXPECT_NEAR(rows[0].object.length_m, 4.5, kTol);
  EXPECT_EQ(rows[0].object.cls, ObjectClass::kCar);
  EXPECT_NEAR(rows[0].object.score, 0.9, kTol);
  EXPECT_EQ(rows[1].object.cls, ObjectClass::kPedestrianGroup);
  EXPECT_NEAR(rows[1].object.yaw_rad, -1e-3, kTol);
}

TEST(ObjectsCsv, AcceptsAByteOrderMark) {
  EXPECT_EQ(parse("\xEF\xBB\xBF" + kHeader + "\n").size(), 0u);
}

TEST(ObjectsCsv, BadHeaderNamesLineOne) {
  const std::string e = parseError("sequence,timestamp,object_id\n");
  EXPECT_NE(e.find("objects.csv:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("header"), std::string::npos) << e;
}

TEST(ObjectsCsv, ErrorsNameFileLineAndField) {
  const std::string ok = "s,1,2,0,0,0,0,1,1,0,car,0.5\n";
  struct Case {
    std::string row;
    std::string field;
  };
  const std::vector<Case> cases{
      {"s,1.5,2,0,0,0,0,1,1,0,car,0.5", "timestamp_us"},
      {"s,1,-2,0,0,0,0,1,1,0,car,0.5", "object_id"},
      {"s,1,2,nan,0,0,0,1,1,0,car,0.5", "x_seq"},
      {"s,1,2,0,inf,0,0,1,1,0,car,0.5", "y_seq"},
      {"s,1,2,0,0,abc,0,1,1,0,car,0.5", "vx_seq"},
      {"s,1,2,0,0,0,0,-1,1,0,car,0.5", "length"},
      {"s,1,2,0,0,0,0,1,1,0,truck,0.5", "class"},
      {"s,1,2,0,0,0,0,1,1,0,car,", "score"},
      {",1,2,0,0,0,0,1,1,0,car,0.5", "sequence"},
  };
  for (const auto& c : cases) {
    const std::string e = parseError(kHeader + "\n" + ok + c.row + "\n");
    EXPECT_NE(e.find("objects.csv:3: field '" + c.field + "'"), std::string::npos)
        << c.row << " → " << e;
  }
  const std::string e = parseError(kHeader + "\n" + ok + "s,1,2\n");
  EXPECT_NE(e.find("objects.csv:3: expected 12 fields, got 3"), std::string::npos) << e;
}

TEST(ObjectsCsv, CsvErrorCarriesLineAndField) {
  try {
    parse(kHeader + "\ns,1,2,0,0,0,0,1,1,0,bus,0.5\n");
    FAIL() << "no error";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.file(), "objects.csv");
    EXPECT_EQ(e.line(), 2u);
    EXPECT_EQ(e.field(), "class");
  }
}

TEST(ObjectsCsv, UnreadableFileIsACsvError) {
  EXPECT_THROW(readObjectsCsv("/nonexistent/objects.csv"), CsvError);
}

TEST(ObjectsCsv, WriterRoundTripsExactly) {
  ObjectRow r;
  r.sequence = "sequence_3";
  r.timestamp_us = 1234567890123;
  r.object.id = 42;
  r.object.cls = ObjectClass::kTwoWheeler;
  r.object.x_m = 0.1 + 0.2;  // not representable in short decimal
  r.object.y_m = -1.0 / 3.0;
  r.object.vx_mps = 1e-20;
  r.object.vy_mps = 12345.678;
  r.object.length_m = 2.0;
  r.object.width_m = 0.8;
  r.object.yaw_rad = 3.0;
  r.object.score = 0.123456789012345;
  const std::string path = ::testing::TempDir() + "/objects_roundtrip.csv";
  writeObjectsCsv(path, {r, r});
  const auto back = readObjectsCsv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].sequence, r.sequence);
  EXPECT_EQ(back[0].timestamp_us, r.timestamp_us);
  EXPECT_EQ(back[0].object.id, 42u);
  EXPECT_EQ(back[0].object.cls, ObjectClass::kTwoWheeler);
  EXPECT_EQ(back[0].object.x_m, r.object.x_m);
  EXPECT_EQ(back[0].object.y_m, r.object.y_m);
  EXPECT_EQ(back[0].object.vx_mps, r.object.vx_mps);
  EXPECT_EQ(back[0].object.vy_mps, r.object.vy_mps);
  EXPECT_EQ(back[0].object.score, r.object.score);
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, kHeader);
}

TEST(ObjectsCsv, WriterRefusesUnusableValues) {
  std::ostringstream out;
  ObjectsCsvWriter w(out);
  ObjectRow r;
  r.sequence = "a,b";
  EXPECT_THROW(w.write(r), std::invalid_argument);
  r.sequence = "a";
  r.object.x_m = std::nan("");
  EXPECT_THROW(w.write(r), std::invalid_argument);
}

TEST(ObjectsCsv, GroupsRowsIntoFrames) {
  const auto rows = parse(kHeader +
                          "\ns,1,1,0,0,0,0,1,1,0,car,0.5\ns,2,2,0,0,0,0,1,1,0,car,0.5\n"
                          "s,1,3,0,0,0,0,1,1,0,car,0.5\n");
  const auto frames = groupObjectsByFrame(rows);
  ASSERT_EQ(frames.size(), 2u);
  const auto& f1 = frames.at({"s", 1});
  ASSERT_EQ(f1.size(), 2u);
  EXPECT_EQ(f1[0].id, 1u);
  EXPECT_EQ(f1[1].id, 3u);
}

TEST(ObjectsGtCsv, ParsesAndMarksNonEvaluableLabels) {
  std::istringstream in(std::string(kObjectsGtCsvHeader) +
                        "\n100,5,0,1,2,3,4,4.5,1.8,0.5\n100,6,9,0,0,0,0,1,1,0\n"
                        "100,7,3,0,0,0,0,12,2.5,0\n");
  const auto rows = parseObjectsGtCsv(in, "objects_gt.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_TRUE(rows[0].evaluable);
  EXPECT_EQ(rows[0].gt.track_id, "5");
  EXPECT_EQ(rows[0].gt.cls, ObjectClass::kCar);
  EXPECT_NEAR(rows[0].gt.vy_mps, 4.0, kTol);
  EXPECT_FALSE(rows[1].evaluable);
  EXPECT_EQ(rows[2].gt.cls, ObjectClass::kLargeVehicle);
  std::istringstream bad(std::string(kObjectsGtCsvHeader) + "\n100,5,12,1,2,3,4,4.5,1.8,0.5\n");
  try {
    parseObjectsGtCsv(bad, "objects_gt.csv");
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_EQ(e.field(), "label_id");
  }
}

LabelledPoint lp(const std::string& id, int label, double x, double y) {
  return LabelledPoint{id, label, x, y};
}

TEST(GtWindow, TrackCountsWhileItHasAPointInTheLastHalfSecond) {
  GtWindow w;
  w.addScan(0, {lp("a", 0, 1, 1), lp("s", 11, 5, 5), lp("", 0, 6, 6), lp("x", 9, 7, 7)});
  EXPECT_TRUE(w.contains("a"));
  EXPECT_FALSE(w.contains("s"));  // static
  EXPECT_FALSE(w.contains("x"));  // label 9 never counts
  EXPECT_EQ(w.tracks().size(), 1u);
  w.addScan(499999, {});
  EXPECT_TRUE(w.contains("a"));  // 0.499999 s old: in the window
  w.addScan(500000, {});
  EXPECT_FALSE(w.contains("a"));  // exactly 0.5 s old: out
  EXPECT_THROW(w.addScan(400000, {}), std::invalid_argument);
}

TEST(GtWindow, CentreIsTheMeanOfTheWindowsPointsAndVelocityTheFittedSlope) {
  GtWindow w;
  // A point pair moving at (2, -1) m/s, seen every 0.1 s.
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.1 * k;
    w.addScan(static_cast<std::int64_t>(k) * 100000,
              {lp("a", 7, 2 * t - 0.2, -t), lp("a", 7, 2 * t + 0.2, -t)});
  }
  const auto& tr = w.tracks().at("a");
  EXPECT_EQ(tr.num_points, 10u);
  EXPECT_EQ(tr.cls, ObjectClass::kPedestrian);
  EXPECT_NEAR(tr.centre_x_m, 0.4, kTol);  // mean time 0.2 s
  EXPECT_NEAR(tr.centre_y_m, -0.2, kTol);
  EXPECT_TRUE(tr.velocity_known);
  EXPECT_NEAR(tr.vx_mps, 2.0, 1e-9);
  EXPECT_NEAR(tr.vy_mps, -1.0, 1e-9);
  auto objs = w.objectsFromPoints();
  ASSERT_EQ(objs.size(), 1u);
  EXPECT_NEAR(objs[0].x_m, 0.4, kTol);
  EXPECT_TRUE(objs[0].velocity_known);
  // At the frame time instead: the fitted track at t = 0.4 s.
  GtWindowConfig c;
  c.centre_at_frame_time = true;
  GtWindow w2(c);
  for (int k = 0; k <= 4; ++k) {
    const double t = 0.1 * k;
    w2.addScan(static_cast<std::int64_t>(k) * 100000, {lp("a", 7, 2 * t, -t)});
  }
  objs = w2.objectsFromPoints();
  EXPECT_NEAR(objs[0].x_m, 0.8, 1e-9);
  EXPECT_NEAR(objs[0].y_m, -0.4, 1e-9);
}

TEST(GtWindow, ShortTracksHaveUnknownVelocityAndBoundsFilterCentres) {
  GtWindow w;
  w.addScan(0, {lp("a", 0, 1, 1), lp("b", 5, 60, 0)});
  const auto objs = w.objectsFromPoints(GridBounds::centredOn(0, 0, 100, 100));
  ASSERT_EQ(objs.size(), 1u);  // b at x = 60 is outside ±50 m
  EXPECT_EQ(objs[0].track_id, "a");
  EXPECT_FALSE(objs[0].velocity_known);
  EXPECT_EQ(objs[0].vx_mps, 0.0);
  EXPECT_NEAR(objs[0].length_m, 0.5, kTol);
  EXPECT_NEAR(objs[0].width_m, 0.5, kTol);
}

TEST(GtWindow, CountedObjectsNeedAPointLabelAndTheGrid) {
  GtWindow w;
  w.addScan(1000, {lp("5", 0, 1, 1)});
  std::vector<GtObject> gts(4);
  gts[0].track_id = "5";  // seen, in grid
  gts[0].label_id = 0;
  gts[1].track_id = "6";  // not seen
  gts[2].track_id = "5";  // seen but outside the grid
  gts[2].x_m = 80;
  gts[3].track_id = "5";  // label 10 never counts
  gts[3].label_id = 10;
  const auto counted = countedObjects(gts, w, GridBounds::centredOn(0, 0, 100, 100));
  ASSERT_EQ(counted.size(), 1u);
  EXPECT_EQ(counted[0].x_m, 0.0);
}

TEST(GtBoxFromPoints, FollowsTheRadarGnnRule) {
  using cluster::Point2;
  auto b = gtBoxFromPoints({Point2{1, 2}});
  EXPECT_NEAR(b.length_m, 0.5, kTol);
  EXPECT_NEAR(b.width_m, 0.5, kTol);
  EXPECT_NEAR(b.cx_m, 1.0, kTol);
  b = gtBoxFromPoints({Point2{0, 0}, Point2{3, 4}});
  EXPECT_NEAR(b.length_m, 5.0, kTol);
  EXPECT_NEAR(b.width_m, 0.5, kTol);
  EXPECT_NEAR(b.yaw_rad, std::atan2(4.0, 3.0), kTol);
  EXPECT_NEAR(b.cx_m, 1.5, kTol);
  b = gtBoxFromPoints({Point2{0, 0}, Point2{0.2, 0}});  // short pair: 0.5 × 0.2, turned
  EXPECT_NEAR(b.length_m, 0.5, kTol);
  EXPECT_NEAR(b.width_m, 0.2, kTol);
  EXPECT_NEAR(std::abs(b.yaw_rad), M_PI / 2, kTol);
  b = gtBoxFromPoints({Point2{0, 0}, Point2{4, 0}, Point2{4, 2}, Point2{0, 2}, Point2{2, 1}});
  EXPECT_NEAR(b.length_m, 4.0, kTol);
  EXPECT_NEAR(b.width_m, 2.0, kTol);
  EXPECT_NEAR(b.yaw_rad, 0.0, kTol);
}

}  // namespace
}  // namespace rdogm::eval
