#include "rdogm/dds/link_emulation.hpp"

#include <atomic>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include "rdogm/dds/participant.hpp"

namespace rdogm::dds {

namespace {

namespace fr = eprosima::fastdds::rtps;
namespace frtps = eprosima::fastrtps::rtps;
using Clock = std::chrono::steady_clock;

std::atomic<std::uint64_t> g_received{0}, g_dropped{0}, g_delayed{0}, g_instances{0};

struct EmulatedLinkDescriptor : fr::ChainingTransportDescriptor {
  EmulatedLinkDescriptor(std::shared_ptr<fr::TransportDescriptorInterface> low,
                         const LinkEmulation& l)
      : fr::ChainingTransportDescriptor(std::move(low)), link(l) {}
  fr::TransportInterface* create_transport() const override;
  LinkEmulation link;
};

/// Drops and delays on the receive side: the datagram is copied and handed to the next receiver
/// by a delivery thread once its delay has passed (one thread per transport, in arrival order,
/// as a fixed-delay link delivers).
class EmulatedLinkTransport : public fr::ChainingTransport {
 public:
  explicit EmulatedLinkTransport(const EmulatedLinkDescriptor& d)
      : fr::ChainingTransport(d),
        descriptor_(d),
        link_(d.link),
        rng_(d.link.seed * 0x9E3779B97F4A7C15ull + g_instances++),
        delay_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(d.link.delay_s))) {
    if (link_.delay_s > 0) worker_ = std::thread([this] { run(); });
  }
  ~EmulatedLinkTransport() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      queue_.clear();
    }
    cv_.notify_all();
    if (worker_.joinable()) worker_.join();
  }

  fr::TransportDescriptorInterface* get_configuration() override { return &descriptor_; }

  bool send(frtps::SenderResource* low_sender_resource, const frtps::octet* send_buffer,
            uint32_t send_buffer_size, frtps::LocatorsIterator* destination_locators_begin,
            frtps::LocatorsIterator* destination_locators_end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low_sender_resource->send(send_buffer, send_buffer_size, destination_locators_begin,
                                     destination_locators_end, timeout);
  }

  void receive(fr::TransportReceiverInterface* next_receiver, const frtps::octet* receive_buffer,
               uint32_t receive_buffer_size, const frtps::Locator_t& local_locator,
               const frtps::Locator_t& remote_locator) override {
    ++g_received;
    std::unique_lock<std::mutex> lock(mutex_);
    if (stop_ || closing_.count(local_locator) > 0) return;  // the channel is going away
    if (link_.loss > 0 && uniform_(rng_) < datagramLoss(link_, receive_buffer_size)) {
      ++g_dropped;
      return;
    }
    if (link_.delay_s <= 0) {
      lock.unlock();
      next_receiver->OnDataReceived(receive_buffer, receive_buffer_size, local_locator,
                                    remote_locator);
      return;
    }
    ++g_delayed;
    queue_.push_back(Datagram{Clock::now() + delay_,
                              std::vector<frtps::octet>(receive_buffer,
                                                        receive_buffer + receive_buffer_size),
                              local_locator, remote_locator, next_receiver});
    lock.unlock();
    cv_.notify_all();
  }

  bool CloseInputChannel(const frtps::Locator_t& loc) override {
    {
      // Nothing queued for this channel may reach its receiver once it is closed.
      std::unique_lock<std::mutex> lock(mutex_);
      closing_.insert(loc);
      for (auto it = queue_.begin(); it != queue_.end();) {
        it = it->local == loc ? queue_.erase(it) : it + 1;
      }
      cv_.wait(lock, [&] { return !(delivering_ && delivering_local_ == loc); });
    }
    const bool closed = fr::ChainingTransport::CloseInputChannel(loc);
    std::lock_guard<std::mutex> lock(mutex_);
    closing_.erase(loc);
    return closed;
  }

 private:
  struct Datagram {
    Clock::time_point due;
    std::vector<frtps::octet> data;
    frtps::Locator_t local, remote;
    fr::TransportReceiverInterface* next = nullptr;
  };

  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      if (queue_.empty()) {
        cv_.wait(lock);
        continue;
      }
      const Clock::time_point due = queue_.front().due;
      if (Clock::now() < due) {
        cv_.wait_until(lock, due);
        continue;
      }
      Datagram d = std::move(queue_.front());
      queue_.pop_front();
      delivering_ = true;
      delivering_local_ = d.local;
      lock.unlock();
      d.next->OnDataReceived(d.data.data(), static_cast<uint32_t>(d.data.size()), d.local,
                             d.remote);
      lock.lock();
      delivering_ = false;
      cv_.notify_all();
    }
  }

  EmulatedLinkDescriptor descriptor_;
  LinkEmulation link_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  Clock::duration delay_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Datagram> queue_;
  std::set<frtps::Locator_t> closing_;
  bool delivering_ = false;
  frtps::Locator_t delivering_local_;
  bool stop_ = false;
  std::thread worker_;
};

fr::TransportInterface* EmulatedLinkDescriptor::create_transport() const {
  return new EmulatedLinkTransport(*this);
}

[[noreturn]] void refuse(const std::string& spec, const std::string& why) {
  throw DdsError("RDOGM_DDS_LINK_EMULATION '" + spec + "': " + why);
}

}  // namespace

double datagramLoss(const LinkEmulation& link, std::size_t payload_bytes) {
  // IPv4: 20-byte header per fragment, fragment payloads a multiple of 8; UDP adds 8 bytes.
  const std::size_t per_fragment = static_cast<std::size_t>((link.mtu_bytes - 20) / 8 * 8);
  const std::size_t fragments = (payload_bytes + 8 + per_fragment - 1) / per_fragment;
  return 1.0 - std::pow(1.0 - link.loss, static_cast<double>(std::max<std::size_t>(1, fragments)));
}

LinkEmulation parseLinkEmulation(const std::string& spec) {
  LinkEmulation link;
  std::stringstream parts(spec);
  std::string part;
  while (std::getline(parts, part, ',')) {
    if (part.empty()) continue;
    const auto eq = part.find('=');
    if (eq == std::string::npos) refuse(spec, "'" + part + "' is not key=value");
    const std::string key = part.substr(0, eq), value = part.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end == value.c_str() || *end != '\0' || !(v == v)) {
      refuse(spec, key + ": '" + value + "' is not a number");
    }
    if (key == "loss") {
      if (!(v >= 0.0 && v < 1.0)) refuse(spec, "loss must be in [0, 1)");
      link.loss = v;
    } else if (key == "delay_ms") {
      if (!(v >= 0.0 && v <= 10000.0)) refuse(spec, "delay_ms must be in [0, 10000]");
      link.delay_s = v * 1e-3;
    } else if (key == "mtu") {
      if (!(v >= 576.0 && v <= 65535.0)) refuse(spec, "mtu must be in [576, 65535]");
      link.mtu_bytes = static_cast<int>(v);
    } else if (key == "seed") {
      if (!(v >= 0.0 && v < 1.8e19)) refuse(spec, "seed must be a non-negative integer");
      link.seed = static_cast<std::uint64_t>(v);
    } else {
      refuse(spec, "unknown key '" + key + "' (loss, delay_ms, mtu, seed)");
    }
  }
  return link;
}

void applyLinkEmulation(const LinkEmulation& link,
                        eprosima::fastdds::dds::DomainParticipantQos& qos) {
  auto& t = qos.transport();
  std::vector<std::shared_ptr<fr::TransportDescriptorInterface>> wrapped;
  for (const auto& d : t.user_transports) {
    if (std::dynamic_pointer_cast<fr::UDPv4TransportDescriptor>(d)) {
      wrapped.push_back(std::make_shared<EmulatedLinkDescriptor>(d, link));
    } else if (!std::dynamic_pointer_cast<fr::ChainingTransportDescriptor>(d)) {
      // Shared memory and others do not cross hosts: an emulated link has none.
      continue;
    } else {
      wrapped.push_back(d);
    }
  }
  if (t.use_builtin_transports || wrapped.empty()) {
    auto udp = std::make_shared<fr::UDPv4TransportDescriptor>();
    if (t.send_socket_buffer_size > 0) udp->sendBufferSize = t.send_socket_buffer_size;
    if (t.listen_socket_buffer_size > 0) udp->receiveBufferSize = t.listen_socket_buffer_size;
    wrapped.push_back(std::make_shared<EmulatedLinkDescriptor>(udp, link));
  }
  t.user_transports = std::move(wrapped);
  t.use_builtin_transports = false;
}

std::string applyLinkEmulationFromEnvironment(eprosima::fastdds::dds::DomainParticipantQos& qos) {
  const char* env = std::getenv("RDOGM_DDS_LINK_EMULATION");
  if (env == nullptr || *env == '\0') return {};
  applyLinkEmulation(parseLinkEmulation(env), qos);
  return env;
}

LinkEmulationCounters linkEmulationCounters() {
  return LinkEmulationCounters{g_received.load(), g_dropped.load(), g_delayed.load()};
}

}  // namespace rdogm::dds
