#include "rdogm/dataset/radar_pcd.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>

#include "rdogm/radarscenes/format_error.hpp"

namespace rdogm::dataset {

using radarscenes::FormatError;

RadarPcdFilter RadarPcdFilter::none() {
  RadarPcdFilter f;
  f.enabled = false;
  return f;
}

RadarPcdStats& RadarPcdStats::operator+=(const RadarPcdStats& o) {
  files += o.files;
  points += o.points;
  kept += o.kept;
  nonfinite += o.nonfinite;
  dropped_invalid_state += o.dropped_invalid_state;
  dropped_dyn_prop += o.dropped_dyn_prop;
  dropped_ambig_state += o.dropped_ambig_state;
  padding_bytes += o.padding_bytes;
  return *this;
}

std::string RadarPcdStats::summary() const {
  std::ostringstream s;
  s << "files " << files << ", points " << points << ", kept " << kept << ", dropped: nonfinite "
    << nonfinite << ", invalid_state " << dropped_invalid_state << ", dyn_prop " << dropped_dyn_prop
    << ", ambig_state " << dropped_ambig_state << "; padding " << padding_bytes << " bytes";
  return s.str();
}

namespace {

enum class Type { kFloat, kSigned, kUnsigned };

struct Field {
  std::string name;
  std::uint64_t size_bytes = 0;  // of one element (1..8 once TYPE is checked)
  Type type = Type::kFloat;
  std::uint64_t count = 1;
  std::uint64_t offset_bytes = 0;  // of the first element in the row
};

struct Header {
  std::vector<Field> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t points = 0;
  std::uint64_t row_bytes = 0;
  std::size_t data_offset = 0;  // first byte after the DATA line
};

// The PCD v0.7 header keys, in the order the format requires.
constexpr std::array<const char*, 10> kKeys = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                               "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

// A header token for an error message: at most 24 characters, non-printable bytes as '?', so the
// message stays one short line whatever the input holds.
std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 24;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  if (token.size() > kMax) out += "...";
  return out + "'";
}

std::optional<std::uint64_t> parseUint(std::string_view token) {
  std::uint64_t v = 0;
  const char* end = token.data() + token.size();
  const auto r = std::from_chars(token.data(), end, v);
  if (token.empty() || r.ec != std::errc() || r.ptr != end) return std::nullopt;
  return v;
}

bool isNumber(std::string_view token) {
  double v = 0.0;
  const char* end = token.data() + token.size();
  const auto r = std::from_chars(token.data(), end, v);
  return !token.empty() && r.ec == std::errc() && r.ptr == end;
}

// Reads the header line by line (comments and blank lines skipped) and checks every key.
class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::string& file) : bytes_(bytes), file_(file) {}

  Header parse() {
    Header h;
    std::size_t num_fields = 0;
    for (const char* key : kKeys) {
      const std::vector<std::string_view> t = nextLine(key);
      const std::size_t n = t.size() - 1;  // values after the key
      const std::string k = key;
      if (k == "VERSION") {
        if (n != 1 || (t[1] != "0.7" && t[1] != ".7")) {
          fail("unsupported VERSION " + (n >= 1 ? quoted(t[1]) : "''") + " (PCD 0.7 expected)");
        }
      } else if (k == "FIELDS") {
        if (n == 0) fail("FIELDS lists no field");
        num_fields = n;
        h.fields.resize(n);
        for (std::size_t i = 0; i < n; ++i) h.fields[i].name = std::string(t[i + 1]);
      } else if (k == "SIZE" || k == "TYPE" || k == "COUNT") {
        if (n != num_fields) {
          fail(k + " has " + std::to_string(n) + " entries for " + std::to_string(num_fields) +
               " FIELDS");
        }
        for (std::size_t i = 0; i < n; ++i) parseFieldEntry(k, t[i + 1], h.fields[i]);
      } else if (k == "WIDTH" || k == "HEIGHT" || k == "POINTS") {
        const auto v = n == 1 ? parseUint(t[1]) : std::nullopt;
        if (!v) fail(k + " is not one non-negative integer");
        (k == "WIDTH" ? h.width : k == "HEIGHT" ? h.height : h.points) = *v;
      } else if (k == "VIEWPOINT") {
        bool ok = n == 7;
        for (std::size_t i = 1; ok && i <= n; ++i) ok = isNumber(t[i]);
        if (!ok) fail("VIEWPOINT is not 7 numbers (tx ty tz qw qx qy qz)");
      } else {  // DATA
        if (n != 1) fail("DATA is not one word (binary expected)");
        if (t[1] == "ascii" || t[1] == "binary_compressed") {
          fail("DATA " + std::string(t[1]) + " is not supported (only DATA binary)");
        }
        if (t[1] != "binary") fail("unknown DATA " + quoted(t[1]) + " (binary expected)");
      }
    }
    h.data_offset = pos_;
    checkSizes(h);
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const { throw FormatError(file_, message); }

  // The tokens of the next header line that is neither blank nor a comment; its first is `key`.
  std::vector<std::string_view> nextLine(const char* key) {
    while (pos_ < bytes_.size()) {
      const std::size_t nl = bytes_.find('\n', pos_);
      const std::size_t end = nl == std::string_view::npos ? bytes_.size() : nl;
      std::string_view line = bytes_.substr(pos_, end - pos_);
      pos_ = nl == std::string_view::npos ? bytes_.size() : nl + 1;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      std::vector<std::string_view> tokens;
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
        const std::size_t b = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        if (i > b) tokens.push_back(line.substr(b, i - b));
      }
      if (tokens.empty() || tokens[0].front() == '#') continue;
      if (tokens[0] != key) {
        fail(std::string("expected the ") + key + " header line, found " + quoted(tokens[0]));
      }
      return tokens;
    }
    fail(std::string("header ends before its ") + key + " line");
  }

  void parseFieldEntry(const std::string& key, std::string_view token, Field& f) const {
    if (key == "TYPE") {
      if (token == "F") {
        f.type = Type::kFloat;
      } else if (token == "I") {
        f.type = Type::kSigned;
      } else if (token == "U") {
        f.type = Type::kUnsigned;
      } else {
        fail("TYPE " + quoted(token) + " of field " + quoted(f.name) + " is not F, I or U");
      }
      const std::uint64_t s = f.size_bytes;
      const bool ok =
          f.type == Type::kFloat ? (s == 4 || s == 8) : (s == 1 || s == 2 || s == 4 || s == 8);
      if (!ok) {
        fail("field " + quoted(f.name) + ": SIZE " + std::to_string(s) + " is not valid for TYPE " +
             std::string(token) + (f.type == Type::kFloat ? " (4 or 8)" : " (1, 2, 4 or 8)"));
      }
      return;
    }
    const auto v = parseUint(token);
    if (!v || *v == 0) {
      fail(key + " " + quoted(token) + " of field " + quoted(f.name) +
           " is not a positive integer");
    }
    if (key == "SIZE") {
      f.size_bytes = *v;  // checked against the TYPE on the next line
    } else {
      f.count = *v;
    }
  }

  // Field offsets, WIDTH × HEIGHT = POINTS, and the data size against POINTS rows.
  void checkSizes(Header& h) const {
    std::uint64_t wh = 0;
    if (__builtin_mul_overflow(h.width, h.height, &wh) || wh != h.points) {
      fail("WIDTH " + std::to_string(h.width) + " x HEIGHT " + std::to_string(h.height) +
           " is not POINTS " + std::to_string(h.points));
    }
    for (Field& f : h.fields) {
      std::uint64_t bytes = 0;
      f.offset_bytes = h.row_bytes;
      if (__builtin_mul_overflow(f.count, f.size_bytes, &bytes) ||
          __builtin_add_overflow(h.row_bytes, bytes, &h.row_bytes)) {
        fail("field " + quoted(f.name) + ": COUNT " + std::to_string(f.count) +
             " makes the row size overflow");
      }
    }
    const std::uint64_t available = bytes_.size() - h.data_offset;
    std::uint64_t needed = 0;
    if (h.points > available || __builtin_mul_overflow(h.points, h.row_bytes, &needed)) {
      fail("POINTS " + std::to_string(h.points) + " is more than the " + std::to_string(available) +
           " data bytes can hold (corrupt header)");
    }
    if (needed > available) {
      fail("data truncated: " + std::to_string(available) + " bytes after the header, POINTS " +
           std::to_string(h.points) + " x " + std::to_string(h.row_bytes) + "-byte rows need " +
           std::to_string(needed));
    }
  }

  std::string_view bytes_;
  const std::string& file_;
  std::size_t pos_ = 0;
};

// Little-endian unsigned value of `size` bytes (1..8), whatever the host's byte order.
std::uint64_t loadLe(const unsigned char* p, std::uint64_t size) {
  std::uint64_t v = 0;
  for (std::uint64_t i = size; i-- > 0;) v = (v << 8) | p[i];
  return v;
}

// Sign-extended value of a `size`-byte two's-complement integer.
std::int64_t toSigned(std::uint64_t v, std::uint64_t size) {
  if (size < 8 && (v >> (8 * size - 1)) != 0) v |= ~std::uint64_t{0} << (8 * size);
  std::int64_t s = 0;
  std::memcpy(&s, &v, sizeof(s));
  return s;
}

double decodeReal(const unsigned char* p, const Field& f) {
  const std::uint64_t v = loadLe(p, f.size_bytes);
  switch (f.type) {
    case Type::kFloat:
      if (f.size_bytes == 4) {
        const auto u = static_cast<std::uint32_t>(v);
        float x = 0.0f;
        std::memcpy(&x, &u, sizeof(x));
        return static_cast<double>(x);
      } else {
        double x = 0.0;
        std::memcpy(&x, &v, sizeof(x));
        return x;
      }
    case Type::kSigned:
      return static_cast<double>(toSigned(v, f.size_bytes));
    case Type::kUnsigned:
      break;
  }
  return static_cast<double>(v);
}

// An integer field (TYPE I or U) as an int, saturated at the int range.
int decodeInt(const unsigned char* p, const Field& f) {
  const std::uint64_t v = loadLe(p, f.size_bytes);
  constexpr std::int64_t kMin = std::numeric_limits<int>::min();
  constexpr std::int64_t kMax = std::numeric_limits<int>::max();
  if (f.type == Type::kUnsigned) {
    return static_cast<int>(std::min<std::uint64_t>(v, static_cast<std::uint64_t>(kMax)));
  }
  return static_cast<int>(std::clamp(toSigned(v, f.size_bytes), kMin, kMax));
}

bool contains(const std::vector<int>& set, int v) {
  return std::find(set.begin(), set.end(), v) != set.end();
}

}  // namespace

RadarPcd parseRadarPcd(std::string_view bytes, const std::string& file,
                       const RadarPcdFilter& filter) {
  const Header h = HeaderParser(bytes, file).parse();

  // The fields we decode; nullptr when absent.
  enum Slot { kX, kY, kZ, kVx, kVy, kVxComp, kVyComp, kRcs, kDynProp, kAmbig, kInvalid, kSlots };
  constexpr std::array<const char*, kSlots> kNames = {
      "x",       "y",   "z",        "vx",          "vy",           "vx_comp",
      "vy_comp", "rcs", "dyn_prop", "ambig_state", "invalid_state"};
  std::array<const Field*, kSlots> slot{};
  for (const Field& f : h.fields) {
    for (std::size_t s = 0; s < kSlots; ++s) {
      if (f.name != kNames[s]) continue;
      if (slot[s] != nullptr) throw FormatError(file, "field " + f.name + " is listed twice");
      if (s >= kDynProp && f.type == Type::kFloat) {
        throw FormatError(file, "field " + f.name + " has TYPE F (an integer field needs I or U)");
      }
      slot[s] = &f;
    }
  }
  std::string missing;
  for (Slot s : {kX, kY, kVx, kVy, kRcs}) {
    if (slot[s] == nullptr) missing += std::string(missing.empty() ? "" : " ") + kNames[s];
  }
  if (!missing.empty()) {
    throw FormatError(file, "FIELDS lacks " + missing + " (a radar PCD needs x y vx vy rcs)");
  }

  RadarPcd out;
  for (const Field& f : h.fields) out.fields.push_back(f.name);
  out.width = h.width;
  out.height = h.height;
  out.has_z = slot[kZ] != nullptr;
  out.has_compensated_velocity = slot[kVxComp] != nullptr && slot[kVyComp] != nullptr;
  out.has_dyn_prop = slot[kDynProp] != nullptr;
  out.has_ambig_state = slot[kAmbig] != nullptr;
  out.has_invalid_state = slot[kInvalid] != nullptr;

  // Trailing bytes: nuScenes' zero padding is accepted, anything else means the header and the data
  // disagree.
  const std::size_t end = h.data_offset + static_cast<std::size_t>(h.points * h.row_bytes);
  const std::string_view trailing = bytes.substr(end);
  if (!trailing.empty()) {
    const bool zeros = std::all_of(trailing.begin(), trailing.end(), [](char c) { return c == 0; });
    if (!zeros || trailing.size() >= kRadarPcdMaxPaddingBytes) {
      const std::string what =
          zeros ? "zero bytes, more than nuScenes' padding" : "bytes that are not zero padding";
      throw FormatError(file, std::to_string(trailing.size()) + " trailing " + what +
                                  " after POINTS " + std::to_string(h.points) + " x " +
                                  std::to_string(h.row_bytes) +
                                  "-byte rows (header and data disagree)");
    }
  }

  RadarPcdStats& st = out.stats;
  st.files = 1;
  st.points = h.points;
  st.padding_bytes = trailing.size();
  out.points.reserve(static_cast<std::size_t>(h.points));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + h.data_offset;
  for (std::uint64_t r = 0; r < h.points; ++r) {
    const unsigned char* row = data + r * h.row_bytes;
    const auto real = [&](Slot s) {
      return slot[s] == nullptr ? 0.0 : decodeReal(row + slot[s]->offset_bytes, *slot[s]);
    };
    const auto integer = [&](Slot s) {
      return slot[s] == nullptr ? -1 : decodeInt(row + slot[s]->offset_bytes, *slot[s]);
    };
    RadarPcdPoint p;
    p.x_m = real(kX);
    p.y_m = real(kY);
    p.z_m = real(kZ);
    p.vx_mps = real(kVx);
    p.vy_mps = real(kVy);
    if (out.has_compensated_velocity) {
      p.vx_comp_mps = real(kVxComp);
      p.vy_comp_mps = real(kVyComp);
    }
    p.rcs_dbsm = real(kRcs);
    p.dyn_prop = integer(kDynProp);
    p.ambig_state = integer(kAmbig);
    p.invalid_state = integer(kInvalid);
    const bool finite = std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m) &&
                        std::isfinite(p.vx_mps) && std::isfinite(p.vy_mps) &&
                        std::isfinite(p.vx_comp_mps) && std::isfinite(p.vy_comp_mps) &&
                        std::isfinite(p.rcs_dbsm);
    if (!finite) {
      ++st.nonfinite;
      continue;
    }
    if (filter.enabled) {
      if (out.has_invalid_state && !contains(filter.invalid_states, p.invalid_state)) {
        ++st.dropped_invalid_state;
        continue;
      }
      if (out.has_dyn_prop &&
          (p.dyn_prop < filter.dyn_prop_min || p.dyn_prop > filter.dyn_prop_max)) {
        ++st.dropped_dyn_prop;
        continue;
      }
      if (out.has_ambig_state && !contains(filter.ambig_states, p.ambig_state)) {
        ++st.dropped_ambig_state;
        continue;
      }
    }
    out.points.push_back(p);
  }
  st.kept = out.points.size();
  return out;
}

RadarPcd readRadarPcd(const std::string& path, const RadarPcdFilter& filter) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(path, std::string("cannot open (") + std::strerror(errno) + ")");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw FormatError(path, "cannot read");
  return parseRadarPcd(bytes, path, filter);
}

}  // namespace rdogm::dataset
