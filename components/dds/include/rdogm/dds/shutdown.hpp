// Clean shutdown on SIGINT / SIGTERM: the handler only sets a flag; the main loop polls it.
#pragma once

#include <chrono>

namespace rdogm::dds {

/// Installs SIGINT and SIGTERM handlers (idempotent).
void installShutdownHandlers();
/// True once SIGINT or SIGTERM arrived (or requestShutdown() was called).
bool shutdownRequested();
void requestShutdown();
/// Sleeps up to `d`, returning early (true) when shutdown is requested.
bool waitForShutdown(std::chrono::nanoseconds d);
/// The signal that requested shutdown (0 if none or requested in-process).
int shutdownSignal();

}  // namespace rdogm::dds
