// A process killed with SIGKILL while it saves leaves the previous complete file: the child (this
// binary re-executed) saves a large map in a loop, a slightly different version each time; it is
// killed at random moments and the file must always load, as one of the versions it reported.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "grid_helpers.hpp"
#include "rdogm/static_map/atomic_file.hpp"
#include "rdogm/static_map/static_map_builder.hpp"

namespace {

using rdogm::static_map::StaticMapBuilder;
using rdogm::static_map::StaticMapParams;

constexpr int kTrials = 12;
constexpr int kMapCells = 500;  // 100 m x 100 m, a checkerboard of static columns: no pruning

StaticMapParams childParams() {
  StaticMapParams p =
      StaticMapParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/static_map.yaml");
  p.update.min_static_observations = 1;
  p.update.min_cell_interval_s = 0.0;
  return p;
}

/// Child: load FILE (or build a large map), then forever: change one column, report
/// "N <nodes>" (the version about to be written), save, report "S <seconds> <bytes>".
int runSaveLoop(const std::string& path) {
  StaticMapBuilder b(childParams());
  rdogm::static_map::IntegrateStats s;
  if (b.loadFile(path) != "") {
    rdogm::GridSnapshot g = rdogm::test::makeGrid(kMapCells, kMapCells, 0.2, 0.0, 0.0, 0);
    for (int row = 0; row < kMapCells; ++row) {
      for (int col = row % 2; col < kMapCells; col += 2) {
        rdogm::test::setCell(g, col, row, rdogm::test::CellState::kStatic, 0.9f);
      }
    }
    if (b.integrate(g, s) != "") return 3;
  }
  std::mt19937 rng(static_cast<unsigned>(::getpid()));
  for (std::int64_t k = 1;; ++k) {
    rdogm::GridSnapshot g = rdogm::test::makeGrid(4, 4, 0.2, -50.0 + (rng() % 400) * 0.2,
                                                  -50.0 + (rng() % 400) * 0.2, k * 1000000);
    for (int i = 0; i < 16; ++i)
      rdogm::test::setCell(g, i % 4, i / 4, rdogm::test::CellState::kStatic, 0.9f);
    if (b.integrate(g, s) != "") return 3;
    std::printf("N %zu\n", b.nodes());
    std::fflush(stdout);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string bytes = b.serializeFile();
    if (rdogm::static_map::writeFileAtomic(path, bytes) != "") return 4;
    std::printf("S %.6f %zu\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                bytes.size());
    std::fflush(stdout);
  }
}

struct Child {
  pid_t pid = -1;
  FILE* out = nullptr;
};

Child spawn(const std::string& path) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execl("/proc/self/exe", "save_loop", "--save-loop", path.c_str(),
            static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(fds[1]);
  return {pid, ::fdopen(fds[0], "r")};
}

TEST(KillDuringSave, SigkillDuringASaveLeavesThePreviousCompleteFile) {
  const std::string path = "/tmp/rdogm_static_map_kill_" + std::to_string(::getpid()) + ".bt";
  std::remove(path.c_str());
  std::mt19937 rng(7);
  std::set<std::size_t> reported;  // node counts of every version a child started to write
  double save_s_sum = 0.0;
  long saves = 0;
  std::size_t bytes = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Child c = spawn(path);
    ASSERT_GT(c.pid, 0);
    ASSERT_NE(c.out, nullptr);
    // Wait for the first completed save of this child, then kill it at a random moment.
    char line[128];
    bool ready = false;
    while (!ready && std::fgets(line, sizeof line, c.out) != nullptr) {
      std::size_t nodes = 0;
      double sec = 0;
      if (std::sscanf(line, "N %zu", &nodes) == 1) reported.insert(nodes);
      if (std::sscanf(line, "S %lf %zu", &sec, &bytes) == 2) ready = true;
    }
    ASSERT_TRUE(ready) << "child did not save";
    std::uniform_int_distribution<int> delay_us(0, 300000);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(c.pid, SIGKILL);
    int status = 0;
    ::waitpid(c.pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    while (std::fgets(line, sizeof line, c.out) != nullptr) {
      std::size_t nodes = 0;
      double sec = 0;
      if (std::sscanf(line, "N %zu", &nodes) == 1) reported.insert(nodes);
      if (std::sscanf(line, "S %lf %zu", &sec, &bytes) == 2) {
        save_s_sum += sec;
        ++saves;
      }
    }
    std::fclose(c.out);

    octomap::OcTree t(0.1);
    ASSERT_TRUE(t.readBinary(path)) << "trial " << trial << ": the file does not load";
    EXPECT_EQ(reported.count(t.size()), 1u)
        << "trial " << trial << ": " << t.size() << " nodes is no version the child wrote";
  }
  std::printf(
      "[ numbers  ] %d SIGKILLs during %ld saves: file always loaded; map %zu nodes, "
      "file %zu bytes, mean save (serialise + write + fsync + rename) %.2f ms\n",
      kTrials, saves, *reported.rbegin(), bytes, saves > 0 ? save_s_sum / saves * 1e3 : 0.0);
  std::remove(path.c_str());
  std::remove((path + ".tmp").c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--save-loop") return runSaveLoop(argv[2]);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
