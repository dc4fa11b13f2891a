// A bounded, ordered hand-off from one producer thread to one worker thread (dogm_node's object
// extraction). Plain C++: no middleware.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rdogm {

/// A bounded queue of reusable Job slots and the one thread that consumes them in order. The
/// producer fills acquire()'s slot and submit()s it; acquire() waits while every slot is taken
/// (lossless: the producer slows down instead of dropping). `process` runs on the worker thread,
/// one job at a time, in submission order.
template <class Job>
class OrderedWorker {
 public:
  OrderedWorker(std::size_t capacity, std::function<void(Job&)> process)
      : slots_(capacity), process_(std::move(process)), thread_([this] { run(); }) {}
  ~OrderedWorker() { stop(); }
  OrderedWorker(const OrderedWorker&) = delete;
  OrderedWorker& operator=(const OrderedWorker&) = delete;

  /// A free slot (waits for one if the worker is behind; `waited` tells whether it had to).
  Job& acquire(bool& waited) {
    std::unique_lock<std::mutex> lock(mutex_);
    waited = count_ == slots_.size();
    free_.wait(lock, [this] { return count_ < slots_.size(); });
    return slots_[(head_ + count_) % slots_.size()];
  }
  /// Hands the slot of the last acquire() to the worker.
  void submit() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++count_;
    }
    ready_.notify_one();
  }
  /// Processes the queued jobs, then joins the worker (idempotent).
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run() {
    for (;;) {
      Job* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return count_ > 0 || stopping_; });
        if (count_ == 0) return;  // stopping and drained
        job = &slots_[head_];
      }
      process_(*job);  // the slot stays taken while it is processed
      {
        std::lock_guard<std::mutex> lock(mutex_);
        head_ = (head_ + 1) % slots_.size();
        --count_;
      }
      free_.notify_one();
    }
  }

  std::vector<Job> slots_;
  std::function<void(Job&)> process_;
  std::mutex mutex_;
  std::condition_variable ready_, free_;
  std::size_t head_ = 0, count_ = 0;
  bool stopping_ = false;
  std::thread thread_;  // last: started once the rest is constructed
};

}  // namespace rdogm
