#include "rdogm/dds/shutdown.hpp"

#include <atomic>
#include <csignal>
#include <thread>

namespace rdogm::dds {

namespace {
volatile std::sig_atomic_t g_signal = 0;
std::atomic<bool> g_requested{false};

extern "C" void onSignal(int sig) {
  g_signal = sig;
  g_requested.store(true);
}
}  // namespace

void installShutdownHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool shutdownRequested() { return g_requested.load(); }
void requestShutdown() { g_requested.store(true); }
int shutdownSignal() { return static_cast<int>(g_signal); }

bool waitForShutdown(std::chrono::nanoseconds d) {
  const auto deadline = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < deadline) {
    if (shutdownRequested()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return shutdownRequested();
}

}  // namespace rdogm::dds
