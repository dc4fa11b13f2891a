// The nuScenes radar PCD parser: synthetic buffers (every type and size, every refusal, the
// non-finite and filter counters) and the real scene-0916 radar key frames where they are present.
#include "rdogm/dataset/radar_pcd.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "../common/process.hpp"
#include "rdogm/radarscenes/format_error.hpp"

namespace fs = std::filesystem;
namespace ds = rdogm::dataset;

namespace {

constexpr const char* kFile = "synthetic.pcd";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One value of a row: a double for F fields, the two's-complement bits for I and U fields.
struct Num {
  Num(double v) : is_float(true), f(v) {}  // NOLINT(runtime/explicit): rows are brace lists
  Num(int v) : bits(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))) {}  // NOLINT
  Num(std::int64_t v) : bits(static_cast<std::uint64_t>(v)) {}                    // NOLINT
  Num(std::uint64_t v) : bits(v) {}                                               // NOLINT
  bool is_float = false;
  double f = 0.0;
  std::uint64_t bits = 0;
};

struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
};

/// Writes a PCD v0.7 binary buffer: header lines from the fields, then the rows little-endian.
/// Elements after the first of a COUNT > 1 field get the value 99 (the parser must ignore them).
class PcdBuilder {
 public:
  explicit PcdBuilder(std::vector<PcdField> fields) : fields_(std::move(fields)) {}

  void addRow(const std::vector<Num>& values) {
    EXPECT_EQ(values.size(), fields_.size());
    ++rows_;
    for (std::size_t i = 0; i < fields_.size() && i < values.size(); ++i) {
      for (int c = 0; c < fields_[i].count; ++c) put(fields_[i], c == 0 ? values[i] : Num(99));
    }
  }

  std::string header() const {
    std::string h = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
    for (const auto& f : fields_) h += " " + f.name;
    h += "\nSIZE";
    for (const auto& f : fields_) h += " " + std::to_string(f.size);
    h += "\nTYPE";
    for (const auto& f : fields_) h += std::string(" ") + f.type;
    h += "\nCOUNT";
    for (const auto& f : fields_) h += " " + std::to_string(f.count);
    const std::string n = std::to_string(rows_);
    return h + "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + n +
           "\nDATA binary\n";
  }

  std::string bytes() const { return header() + data_; }

 private:
  void put(const PcdField& f, const Num& v) {
    std::uint64_t bits = v.bits;
    if (f.type == 'F' && f.size == 4) {
      const float x = static_cast<float>(v.f);
      std::uint32_t u = 0;
      std::memcpy(&u, &x, sizeof(u));
      bits = u;
    } else if (f.type == 'F') {
      std::memcpy(&bits, &v.f, sizeof(bits));
    } else if (v.is_float) {
      bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(v.f));
    }
    for (int b = 0; b < f.size; ++b) data_ += static_cast<char>((bits >> (8 * b)) & 0xff);
  }

  std::vector<PcdField> fields_;
  std::string data_;
  std::size_t rows_ = 0;
};

/// The nuScenes radar layout (the 18 fields of every samples/RADAR_* file).
std::vector<PcdField> nuscenesFields() {
  return {{"x", 4, 'F'},
          {"y", 4, 'F'},
          {"z", 4, 'F'},
          {"dyn_prop", 1, 'I'},
          {"id", 2, 'I'},
          {"rcs", 4, 'F'},
          {"vx", 4, 'F'},
          {"vy", 4, 'F'},
          {"vx_comp", 4, 'F'},
          {"vy_comp", 4, 'F'},
          {"is_quality_valid", 1, 'I'},
          {"ambig_state", 1, 'I'},
          {"x_rms", 1, 'I'},
          {"y_rms", 1, 'I'},
          {"invalid_state", 1, 'I'},
          {"pdh0", 1, 'I'},
          {"vx_rms", 1, 'I'},
          {"vy_rms", 1, 'I'}};
}

/// A nuScenes row: position, velocities, rcs and the three filtered states (others fixed).
std::vector<Num> nuscenesRow(double x, double y, double rcs, int dyn_prop, int ambig_state,
                             int invalid_state, double vx = 1.0, double vy = -0.5) {
  return {x,      y, 0.5,         dyn_prop, 7, rcs,           vx, vy, 0.25,
          -0.125, 1, ambig_state, 3,        4, invalid_state, 1,  2,  3};
}

/// Three valid points in the nuScenes layout.
std::string nuscenesBuffer() {
  PcdBuilder b(nuscenesFields());
  b.addRow(nuscenesRow(12.5, -3.25, 7.5, 0, 3, 0));
  b.addRow(nuscenesRow(40.0, 8.0, -5.0, 1, 3, 0));
  b.addRow(nuscenesRow(3.0, 0.0, 0.0, 2, 3, 0));
  return b.bytes();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const rdogm::radarscenes::FormatError& e) {
    return e.what();
  }
  return "";
}

std::string parseError(const std::string& bytes) {
  return errorOf([&] { ds::parseRadarPcd(bytes, kFile); });
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

using rdogm::test::TempDir;

}  // namespace

TEST(RadarPcd, DecodesEveryTypeAndSizeValueByValue) {
  PcdBuilder b({{"x", 4, 'F'},
                {"y", 8, 'F'},
                {"_", 1, 'U', 2},  // padding field: skipped
                {"z", 1, 'I'},
                {"rcs", 2, 'I'},
                {"vx", 4, 'I'},
                {"id", 4, 'I'},
                {"vy", 8, 'I'},
                {"vx_comp", 1, 'U'},
                {"vy_comp", 2, 'U'},
                {"dyn_prop", 4, 'U'},
                {"ambig_state", 8, 'U'},
                {"invalid_state", 2, 'I', 3}});
  constexpr std::int64_t i64min = std::numeric_limits<std::int64_t>::min();
  constexpr std::int64_t i64max = std::numeric_limits<std::int64_t>::max();
  constexpr std::uint64_t u64max = std::numeric_limits<std::uint64_t>::max();
  b.addRow({1.5, -2.25, 0, -128, -32768, std::int64_t{-2147483648LL}, 5, i64min, 255, 65535,
            std::uint64_t{0xffffffffu}, u64max, -32768});
  b.addRow({0.1, 1e300, 0, 127, 32767, 2147483647, -5, i64max, 0, 1, 7, std::uint64_t{3}, 17});
  const ds::RadarPcd pcd = ds::parseRadarPcd(b.bytes(), kFile, ds::RadarPcdFilter::none());
  ASSERT_EQ(pcd.points.size(), 2u);
  EXPECT_EQ(pcd.fields.size(), 13u);
  EXPECT_EQ(pcd.width, 2u);
  EXPECT_EQ(pcd.height, 1u);
  EXPECT_TRUE(pcd.has_z && pcd.has_compensated_velocity && pcd.has_dyn_prop &&
              pcd.has_ambig_state && pcd.has_invalid_state);
  const ds::RadarPcdPoint& p = pcd.points[0];
  EXPECT_EQ(p.x_m, 1.5);                                      // F4
  EXPECT_EQ(p.y_m, -2.25);                                    // F8
  EXPECT_EQ(p.z_m, -128.0);                                   // I1
  EXPECT_EQ(p.rcs_dbsm, -32768.0);                            // I2
  EXPECT_EQ(p.vx_mps, -2147483648.0);                         // I4
  EXPECT_EQ(p.vy_mps, static_cast<double>(i64min));           // I8
  EXPECT_EQ(p.vx_comp_mps, 255.0);                            // U1
  EXPECT_EQ(p.vy_comp_mps, 65535.0);                          // U2
  EXPECT_EQ(p.dyn_prop, std::numeric_limits<int>::max());     // U4 0xffffffff saturates
  EXPECT_EQ(p.ambig_state, std::numeric_limits<int>::max());  // U8 2^64 - 1 saturates
  EXPECT_EQ(p.invalid_state, -32768);                         // I2, first of COUNT 3
  const ds::RadarPcdPoint& q = pcd.points[1];
  EXPECT_EQ(q.x_m, static_cast<double>(0.1f));
  EXPECT_EQ(q.y_m, 1e300);
  EXPECT_EQ(q.z_m, 127.0);
  EXPECT_EQ(q.rcs_dbsm, 32767.0);
  EXPECT_EQ(q.vx_mps, 2147483647.0);
  EXPECT_EQ(q.vy_mps, static_cast<double>(i64max));
  EXPECT_EQ(q.vx_comp_mps, 0.0);
  EXPECT_EQ(q.vy_comp_mps, 1.0);
  EXPECT_EQ(q.dyn_prop, 7);
  EXPECT_EQ(q.ambig_state, 3);
  EXPECT_EQ(q.invalid_state, 17);
  EXPECT_EQ(pcd.stats.points, 2u);
  EXPECT_EQ(pcd.stats.kept, 2u);
  EXPECT_EQ(pcd.stats.nonfinite, 0u);
}

TEST(RadarPcd, NuscenesLayoutDecodesWithTheDevkitDefaults) {
  const ds::RadarPcd pcd = ds::parseRadarPcd(nuscenesBuffer(), kFile);
  ASSERT_EQ(pcd.points.size(), 3u);
  EXPECT_EQ(pcd.fields.size(), 18u);
  const ds::RadarPcdPoint& p = pcd.points[1];
  EXPECT_EQ(p.x_m, 40.0);
  EXPECT_EQ(p.y_m, 8.0);
  EXPECT_EQ(p.z_m, 0.5);
  EXPECT_EQ(p.rcs_dbsm, -5.0);
  EXPECT_EQ(p.vx_mps, 1.0);
  EXPECT_EQ(p.vy_mps, -0.5);
  EXPECT_EQ(p.vx_comp_mps, 0.25);
  EXPECT_EQ(p.vy_comp_mps, -0.125);
  EXPECT_EQ(p.dyn_prop, 1);
  EXPECT_EQ(p.ambig_state, 3);
  EXPECT_EQ(p.invalid_state, 0);
  EXPECT_EQ(pcd.stats.kept, 3u);
  EXPECT_EQ(pcd.stats.padding_bytes, 0u);
}

TEST(RadarPcd, OptionalFieldsAbsentAreZeroOrMinusOneAndFlagged) {
  PcdBuilder b({{"x", 4, 'F'}, {"y", 4, 'F'}, {"vx", 4, 'F'}, {"vy", 4, 'F'}, {"rcs", 4, 'F'}});
  b.addRow({1.0, 2.0, 3.0, 4.0, 5.0});
  const ds::RadarPcd pcd = ds::parseRadarPcd(b.bytes(), kFile);  // rules of absent fields: off
  ASSERT_EQ(pcd.points.size(), 1u);
  EXPECT_FALSE(pcd.has_z || pcd.has_compensated_velocity || pcd.has_dyn_prop ||
               pcd.has_ambig_state || pcd.has_invalid_state);
  const ds::RadarPcdPoint& p = pcd.points[0];
  EXPECT_EQ(p.rcs_dbsm, 5.0);
  EXPECT_EQ(p.z_m, 0.0);
  EXPECT_EQ(p.vx_comp_mps, 0.0);
  EXPECT_EQ(p.vy_comp_mps, 0.0);
  EXPECT_EQ(p.dyn_prop, -1);
  EXPECT_EQ(p.ambig_state, -1);
  EXPECT_EQ(p.invalid_state, -1);
}

TEST(RadarPcd, HeaderWithoutRcsIsRefusedNamingTheFile) {
  PcdBuilder b({{"x", 4, 'F'}, {"y", 4, 'F'}, {"vx", 4, 'F'}, {"vy", 4, 'F'}});
  b.addRow({1.0, 2.0, 3.0, 4.0});
  const std::string e = parseError(b.bytes());
  EXPECT_EQ(e.rfind(std::string(kFile) + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("lacks rcs"), std::string::npos) << e;

  PcdBuilder c({{"x", 4, 'F'}, {"rcs", 4, 'F'}});
  c.addRow({1.0, 2.0});
  EXPECT_NE(parseError(c.bytes()).find("lacks y vx vy"), std::string::npos)
      << parseError(c.bytes());
}

TEST(RadarPcd, TruncatedDataIsRefused) {
  std::string bytes = nuscenesBuffer();
  bytes.pop_back();
  const std::string e = parseError(bytes);
  EXPECT_NE(e.find(std::string(kFile) + ": data truncated: 128 bytes after the header, POINTS 3 x "
                                        "43-byte rows need 129"),
            std::string::npos)
      << e;
}

TEST(RadarPcd, TrailingBytesAreRefusedExceptNuscenesZeroPadding) {
  const std::string good = nuscenesBuffer();
  std::string e = parseError(good + "\x01");
  EXPECT_NE(e.find("1 trailing bytes that are not zero padding after POINTS 3"), std::string::npos)
      << e;
  e = parseError(good + std::string(100, '\0') + "x");
  EXPECT_NE(e.find("101 trailing bytes that are not zero padding"), std::string::npos) << e;
  e = parseError(good + std::string(ds::kRadarPcdMaxPaddingBytes, '\0'));
  EXPECT_NE(e.find("4096 trailing zero bytes, more than nuScenes' padding"), std::string::npos)
      << e;
  // nuScenes writes header + zeros = 4096 bytes after the rows: accepted and counted.
  const ds::RadarPcd pcd = ds::parseRadarPcd(good + std::string(3728, '\0'), kFile);
  EXPECT_EQ(pcd.points.size(), 3u);
  EXPECT_EQ(pcd.stats.padding_bytes, 3728u);
}

TEST(RadarPcd, WidthTimesHeightNotPointsIsRefused) {
  const std::string bytes = replaced(nuscenesBuffer(), "HEIGHT 1\n", "HEIGHT 2\n");
  EXPECT_EQ(parseError(bytes), std::string(kFile) + ": WIDTH 3 x HEIGHT 2 is not POINTS 3");
}

TEST(RadarPcd, AsciiAndCompressedDataAreRefused) {
  EXPECT_EQ(parseError(replaced(nuscenesBuffer(), "DATA binary", "DATA ascii")),
            std::string(kFile) + ": DATA ascii is not supported (only DATA binary)");
  EXPECT_EQ(parseError(replaced(nuscenesBuffer(), "DATA binary", "DATA binary_compressed")),
            std::string(kFile) + ": DATA binary_compressed is not supported (only DATA binary)");
}

TEST(RadarPcd, MalformedHeadersAreRefusedWithOneLine) {
  const std::string good = nuscenesBuffer();
  const std::string viewpoint = "VIEWPOINT 0 0 0 1 0 0 0\n";
  const std::string size_line = "SIZE 4 4 4 1 2 4 4 4 4 4 1 1 1 1 1 1 1 1\n";
  const std::string type_line = "TYPE F F F I I F F F F F I I I I I I I I\n";
  struct Case {
    std::string input;
    std::string message;  // expected after "synthetic.pcd: "
  };
  const std::vector<Case> cases = {
      {"", "header ends before its VERSION line"},
      {good.substr(0, good.find("DATA")), "header ends before its DATA line"},
      {replaced(good, viewpoint, ""), "expected the VIEWPOINT header line, found 'POINTS'"},
      {replaced(good, size_line + type_line, type_line + size_line),
       "expected the SIZE header line, found 'TYPE'"},
      {replaced(good, "VERSION 0.7", "VERSION 0.6"),
       "unsupported VERSION '0.6' (PCD 0.7 expected)"},
      {replaced(good, "SIZE 4 4 4 1 2", "SIZE 4 4 1 2"), "SIZE has 17 entries for 18 FIELDS"},
      {replaced(good, "TYPE F F F I I", "TYPE F F X I I"),
       "TYPE 'X' of field 'z' is not F, I or U"},
      {replaced(good, "SIZE 4 4 4", "SIZE 4 4 2"),
       "field 'z': SIZE 2 is not valid for TYPE F (4 or 8)"},
      {replaced(good, "SIZE 4 4 4 1", "SIZE 4 4 4 3"),
       "field 'dyn_prop': SIZE 3 is not valid for TYPE I (1, 2, 4 or 8)"},
      {replaced(good, "SIZE 4 4 4 1", "SIZE 4 4 4 16"),
       "field 'dyn_prop': SIZE 16 is not valid for TYPE I (1, 2, 4 or 8)"},
      {replaced(good, "COUNT 1 1", "COUNT 0 1"),
       "COUNT '0' of field 'x' is not a positive integer"},
      {replaced(good, "COUNT 1 1", "COUNT 18446744073709551615 1"),
       "field 'x': COUNT 18446744073709551615 makes the row size overflow"},
      {replaced(good, "WIDTH 3", "WIDTH three"), "WIDTH is not one non-negative integer"},
      {replaced(good, "POINTS 3", "POINTS -3"), "POINTS is not one non-negative integer"},
      {replaced(replaced(good, "WIDTH 3", "WIDTH 1000000000000000"), "POINTS 3",
                "POINTS 1000000000000000"),
       "POINTS 1000000000000000 is more than the 129 data bytes can hold (corrupt header)"},
      {replaced(good, viewpoint, "VIEWPOINT 0 0 0 1 0 0\n"),
       "VIEWPOINT is not 7 numbers (tx ty tz qw qx qy qz)"},
      {replaced(good, "DATA binary", "DATA"), "DATA is not one word (binary expected)"},
      {replaced(good, "DATA binary", "DATA binary2"), "unknown DATA 'binary2' (binary expected)"},
      {replaced(good, "FIELDS x y z dyn_prop", "FIELDS x y z y"), "field y is listed twice"},
      {replaced(good, "TYPE F F F I", "TYPE F F F F"),
       "field 'dyn_prop': SIZE 1 is not valid for TYPE F (4 or 8)"},
      {replaced(good, "COUNT 1 1 1 1", "COUNT 1 1 1 2"),
       "data truncated: 129 bytes after the header, POINTS 3 x 44-byte rows need 132"},
      {replaced(good, "FIELDS x", std::string("FIELDS \x01\xff") + std::string(40, 'q')),
       "FIELDS lacks x (a radar PCD needs x y vx vy rcs)"},
      {replaced(good, "VERSION", std::string("\x7f") + std::string(40, 'V')),
       "expected the VERSION header line, found '?" + std::string(23, 'V') + "...'"},
  };
  for (const Case& c : cases) {
    const std::string e = parseError(c.input);
    EXPECT_EQ(e, std::string(kFile) + ": " + c.message);
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // An integer field of TYPE F (with a size a float can have) is refused.
  PcdBuilder b({{"x", 4, 'F'},
                {"y", 4, 'F'},
                {"vx", 4, 'F'},
                {"vy", 4, 'F'},
                {"rcs", 4, 'F'},
                {"dyn_prop", 4, 'F'}});
  b.addRow({1.0, 2.0, 3.0, 4.0, 5.0, 1.0});
  EXPECT_EQ(parseError(b.bytes()),
            std::string(kFile) + ": field dyn_prop has TYPE F (an integer field needs I or U)");
}

TEST(RadarPcd, CommentsBlankLinesAndCrlfInTheHeaderAreAccepted) {
  std::string bytes = replaced(nuscenesBuffer(), "VERSION 0.7\n", "# a comment\n\nVERSION 0.7\r\n");
  bytes = replaced(bytes, "WIDTH 3\n", "WIDTH 3\n# another\n");
  EXPECT_EQ(ds::parseRadarPcd(bytes, kFile).points.size(), 3u);
}

TEST(RadarPcd, NonFinitePointsAreSkippedAndCounted) {
  PcdBuilder b(nuscenesFields());
  b.addRow(nuscenesRow(kNaN, 1.0, 0.0, 0, 3, 0));
  b.addRow(nuscenesRow(1.0, kInf, 0.0, 0, 3, 0));
  b.addRow(nuscenesRow(1.0, 1.0, kNaN, 0, 3, 0));
  b.addRow(nuscenesRow(1.0, 1.0, 0.0, 0, 3, 0, kNaN));
  b.addRow(nuscenesRow(1.0, 1.0, 0.0, 0, 3, 0, 1.0, -kInf));
  b.addRow(nuscenesRow(2.0, 3.0, 4.0, 0, 3, 0));
  for (const auto& filter : {ds::RadarPcdFilter{}, ds::RadarPcdFilter::none()}) {
    const ds::RadarPcd pcd = ds::parseRadarPcd(b.bytes(), kFile, filter);
    ASSERT_EQ(pcd.points.size(), 1u);
    EXPECT_EQ(pcd.points[0].x_m, 2.0);
    EXPECT_EQ(pcd.stats.points, 6u);
    EXPECT_EQ(pcd.stats.nonfinite, 5u);
    EXPECT_EQ(pcd.stats.kept, 1u);
  }
}

TEST(RadarPcd, EachFilterRuleIsCounted) {
  PcdBuilder b(nuscenesFields());
  b.addRow(nuscenesRow(1.0, 0.0, 0.0, 0, 3, 0));  // kept
  b.addRow(nuscenesRow(2.0, 0.0, 0.0, 6, 3, 0));  // kept (dyn_prop 6 is the range's end)
  b.addRow(nuscenesRow(3.0, 0.0, 0.0, 0, 3, 1));  // invalid_state
  b.addRow(nuscenesRow(4.0, 0.0, 0.0, 0, 3, 17));
  b.addRow(nuscenesRow(5.0, 0.0, 0.0, 7, 3, 0));  // dyn_prop
  b.addRow(nuscenesRow(6.0, 0.0, 0.0, -1, 3, 0));
  b.addRow(nuscenesRow(7.0, 0.0, 0.0, 0, 2, 0));  // ambig_state
  b.addRow(nuscenesRow(8.0, 0.0, 0.0, 0, 4, 0));
  b.addRow(nuscenesRow(9.0, 0.0, 0.0, 0, 0, 0));
  b.addRow(nuscenesRow(10.0, 0.0, 0.0, 7, 0, 5));  // all three: counted by the first rule only
  const std::string bytes = b.bytes();

  const ds::RadarPcd pcd = ds::parseRadarPcd(bytes, kFile);
  ASSERT_EQ(pcd.points.size(), 2u);
  EXPECT_EQ(pcd.points[0].x_m, 1.0);
  EXPECT_EQ(pcd.points[1].x_m, 2.0);
  EXPECT_EQ(pcd.stats.dropped_invalid_state, 3u);
  EXPECT_EQ(pcd.stats.dropped_dyn_prop, 2u);
  EXPECT_EQ(pcd.stats.dropped_ambig_state, 3u);
  EXPECT_EQ(pcd.stats.kept + pcd.stats.nonfinite + pcd.stats.dropped_invalid_state +
                pcd.stats.dropped_dyn_prop + pcd.stats.dropped_ambig_state,
            pcd.stats.points);

  const ds::RadarPcd all = ds::parseRadarPcd(bytes, kFile, ds::RadarPcdFilter::none());
  EXPECT_EQ(all.points.size(), 10u);
  EXPECT_EQ(
      all.stats.dropped_invalid_state + all.stats.dropped_dyn_prop + all.stats.dropped_ambig_state,
      0u);

  ds::RadarPcdFilter wide;
  wide.invalid_states = {0, 1, 17};
  wide.dyn_prop_min = -1;
  wide.dyn_prop_max = 7;
  wide.ambig_states = {2, 3, 4};
  const ds::RadarPcd some = ds::parseRadarPcd(bytes, kFile, wide);
  EXPECT_EQ(some.points.size(), 8u);
  EXPECT_EQ(some.stats.dropped_invalid_state, 1u);
  EXPECT_EQ(some.stats.dropped_ambig_state, 1u);
}

TEST(RadarPcd, FileOverloadReadsAndNamesTheFile) {
  TempDir tmp;
  const fs::path path = tmp.path() / "radar.pcd";
  {
    std::ofstream out(path, std::ios::binary);
    out << nuscenesBuffer();
  }
  const ds::RadarPcd pcd = ds::readRadarPcd(path.string());
  EXPECT_EQ(pcd.points.size(), 3u);
  const fs::path missing = tmp.path() / "absent.pcd";
  const std::string e = errorOf([&] { ds::readRadarPcd(missing.string()); });
  EXPECT_EQ(e.rfind(missing.string() + ": cannot open", 0), 0u) << e;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << replaced(nuscenesBuffer(), "DATA binary", "DATA ascii");
  }
  EXPECT_EQ(errorOf([&] { ds::readRadarPcd(path.string()); }),
            path.string() + ": DATA ascii is not supported (only DATA binary)");
}

TEST(RadarPcd, StatsAddUpAndSummarise) {
  ds::RadarPcdStats a;
  a.files = 1;
  a.points = 10;
  a.kept = 6;
  a.nonfinite = 1;
  a.dropped_invalid_state = 2;
  a.dropped_ambig_state = 1;
  a.padding_bytes = 3728;
  ds::RadarPcdStats total;
  total += a;
  total += a;
  EXPECT_EQ(total.summary(),
            "files 2, points 20, kept 12, dropped: nonfinite 2, invalid_state 4, dyn_prop 0, "
            "ambig_state 2; padding 7456 bytes");
}

// The real nuScenes scene-0916 radar key frames (../shared/data, CC BY-NC-SA: read only here).
TEST(RadarPcdNuscenes, Scene0916EveryRadarSampleParses) {
  const fs::path root = fs::path(RDOGM_SHARED_DIR) / "data" / "nuscenes-scene-0916";
  if (!fs::is_directory(root / "samples")) {
    GTEST_SKIP() << "nuScenes scene-0916 not found at " << root.string()
                 << " (shared test data, not in the repository)";
  }
  std::vector<fs::path> files;
  for (const auto& dir : fs::directory_iterator(root / "samples")) {
    if (!dir.is_directory() || dir.path().filename().string().rfind("RADAR_", 0) != 0) continue;
    for (const auto& f : fs::directory_iterator(dir.path())) {
      if (f.path().extension() == ".pcd") files.push_back(f.path());
    }
  }
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files.size(), 205u);

  std::map<std::string, ds::RadarPcdStats> per_radar;
  ds::RadarPcdStats all_points, filtered;
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    ds::RadarPcd pcd;
    ASSERT_NO_THROW(pcd = ds::readRadarPcd(f.string(), ds::RadarPcdFilter::none()));
    const ds::RadarPcd kept = ds::readRadarPcd(f.string());

    // POINTS read from the header text here, independently of the parser.
    const std::string bytes = readBytes(f);
    const std::size_t at = bytes.find("\nPOINTS ");
    ASSERT_NE(at, std::string::npos);
    const std::uint64_t points = std::stoull(bytes.substr(at + 8, 20));
    const std::size_t header_bytes = bytes.find("DATA binary\n") + 12;
    EXPECT_EQ(pcd.stats.points, points);
    EXPECT_EQ(pcd.stats.kept + pcd.stats.nonfinite, points);
    EXPECT_EQ(kept.stats.kept + kept.stats.nonfinite + kept.stats.dropped_invalid_state +
                  kept.stats.dropped_dyn_prop + kept.stats.dropped_ambig_state,
              points);
    EXPECT_EQ(header_bytes + points * 43 + pcd.stats.padding_bytes, bytes.size());
    EXPECT_EQ(header_bytes + pcd.stats.padding_bytes, 4096u);  // nuScenes' layout
    EXPECT_EQ(pcd.fields.size(), 18u);
    EXPECT_TRUE(pcd.has_z && pcd.has_compensated_velocity && pcd.has_dyn_prop &&
                pcd.has_ambig_state && pcd.has_invalid_state);
    for (const ds::RadarPcdPoint& p : pcd.points) {
      EXPECT_LT(std::abs(p.x_m), 300.0);
      EXPECT_LT(std::abs(p.y_m), 300.0);
      EXPECT_GE(p.rcs_dbsm, -64.0);
      EXPECT_LE(p.rcs_dbsm, 64.0);
      EXPECT_LT(std::hypot(p.vx_mps, p.vy_mps), 150.0);
      EXPECT_GE(p.dyn_prop, 0);
      EXPECT_LE(p.dyn_prop, 7);
      EXPECT_GE(p.ambig_state, 0);
      EXPECT_LE(p.ambig_state, 4);
      EXPECT_GE(p.invalid_state, 0);
      EXPECT_LE(p.invalid_state, 17);
    }
    per_radar[f.parent_path().filename().string()] += kept.stats;
    all_points += pcd.stats;
    filtered += kept.stats;
  }
  for (const auto& [radar, stats] : per_radar) {
    std::cout << "[ nuScenes ] " << radar << " (devkit filter): " << stats.summary() << "\n";
  }
  std::cout << "[ nuScenes ] all, no filter: " << all_points.summary() << "\n"
            << "[ nuScenes ] all, devkit filter: " << filtered.summary() << "\n";
  EXPECT_EQ(all_points.files, 205u);
  EXPECT_GT(filtered.kept, 0u);
  EXPECT_LT(filtered.kept, all_points.kept);
}
