// Helpers shared by the libFuzzer targets of tests/fuzz (docs/reliability.md, "Fuzzing").
#pragma once

#include <stdlib.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fastdds/rtps/common/SerializedPayload.h"
#include "rdogm/common/types.hpp"

namespace rdogm::fuzz {

namespace fs = std::filesystem;

/// A broken invariant: printed and aborted, so libFuzzer reports it as a crash with the input.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// A private scratch directory, in /dev/shm when there is one (files rewritten on every run stay
/// in memory), removed when the process exits normally.
class ScratchDir {
 public:
  ScratchDir() {
    const fs::path base =
        fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    std::string tmpl = (base / "rdogm_fuzz_XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr)
      finding("cannot create a scratch directory in " + base.string());
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline void writeFile(const fs::path& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) finding("cannot write " + path.string());
}

inline std::vector<std::uint8_t> readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) finding("cannot read " + path.string());
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

/// Deserialises a CDR payload (encapsulation header first) the way a DataReader does: with the
/// fastddsgen PubSubType. False when the type support refuses the bytes.
template <typename PubSubType, typename Msg>
bool deserializeCdr(const std::uint8_t* data, std::size_t size, Msg& msg) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  PubSubType type;
  return type.deserialize(&payload, &msg);
}

/// Serialises a message into a CDR payload (encapsulation header first), as a DataWriter does.
template <typename PubSubType, typename Msg>
std::vector<std::uint8_t> serializeCdr(const Msg& msg) {
  PubSubType type;
  Msg copy = msg;
  const std::uint32_t size = type.getSerializedSizeProvider(&copy)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  if (!type.serialize(&copy, &payload)) finding("cannot serialise a seed message");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

/// Every cell of a snapshot: four probabilities in [0, 1] summing to 1 (the grid contract of
/// docs/reliability.md); array sizes consistent.
inline void checkSnapshot(const GridSnapshot& g) {
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  if (g.p_unknown.size() != n || g.p_free.size() != n || g.p_static.size() != n ||
      g.p_dynamic.size() != n) {
    finding("snapshot arrays do not match the grid size");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float p[4] = {g.p_unknown[i], g.p_free[i], g.p_static[i], g.p_dynamic[i]};
    double sum = 0.0;
    for (float v : p) {
      if (!(v >= 0.0f && v <= 1.0f))
        finding("cell " + std::to_string(i) + " has a probability " + std::to_string(v));
      sum += v;
    }
    if (!(std::abs(sum - 1.0) < 1e-3))
      finding("cell " + std::to_string(i) + " sums to " + std::to_string(sum));
  }
  const std::size_t m = g.vel_cells.size();
  if (g.mean_vx.size() != m || g.mean_vy.size() != m || g.var_vx.size() != m ||
      g.var_vy.size() != m || g.cov_vxy.size() != m) {
    finding("snapshot velocity arrays differ in size");
  }
  for (std::uint32_t c : g.vel_cells) {
    if (c >= n) finding("velocity cell " + std::to_string(c) + " outside the grid");
  }
}

}  // namespace rdogm::fuzz
