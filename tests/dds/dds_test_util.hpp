// Helpers for the loopback DDS tests: the test's own domain id (from ctest's ENVIRONMENT) and the
// project's profile files.
#pragma once

#include <chrono>
#include <cstdlib>
#include <string>

namespace rdogm::test {

/// Each DDS test has its own domain id, set by ctest (RDOGM_TEST_DOMAIN); shared memory crosses
/// network namespaces, so two tests on one domain would see each other.
inline int testDomain() {
  const char* env = std::getenv("RDOGM_TEST_DOMAIN");
  return env != nullptr ? std::atoi(env) : 99;
}

inline std::string profile(const std::string& name) {
  return std::string(RDOGM_CONFIG_DIR) + "/dds/" + name;
}

inline constexpr auto kMatchTimeout = std::chrono::seconds(10);

}  // namespace rdogm::test
