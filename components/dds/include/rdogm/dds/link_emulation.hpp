// Network link emulation inside Fast DDS, for tests of a pipeline across hosts on kernels without
// `tc netem`: every UDPv4 transport of a participant is wrapped in a chaining transport that drops
// received datagrams as a lossy Ethernet link would and delivers the others after a fixed delay
// (docs/dds.md, "Across ECUs"). The loss is per link-layer frame, as netem's on a real interface:
// a UDP datagram larger than one frame travels as IPv4 fragments of MTU − 20 bytes and is lost when
// any fragment is. Enabled per process by the environment variable RDOGM_DDS_LINK_EMULATION, e.g.
// "loss=0.01,delay_ms=2" (optionally mtu=BYTES, default 1500, and seed=N); shared memory is left
// out (a real link between hosts has none). Off when the variable is unset or empty.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace rdogm::dds {

struct LinkEmulation {
  double loss = 0.0;        ///< probability that a link-layer frame is lost, [0, 1)
  int mtu_bytes = 1500;     ///< frame payload (IP packet) size of the link
  double delay_s = 0.0;     ///< delivery delay of every other datagram, seconds
  std::uint64_t seed = 1;   ///< of the drop decisions
};

/// Probability that a UDP datagram with `payload_bytes` of payload is lost: one minus the chance
/// that each of its IPv4 fragments arrives.
double datagramLoss(const LinkEmulation& link, std::size_t payload_bytes);

/// "loss=P,delay_ms=D[,mtu=BYTES][,seed=N]" (any order, each optional). Throws DdsError naming the part it
/// refuses (unknown key, a value that is not a number or is out of range).
LinkEmulation parseLinkEmulation(const std::string& spec);

/// Wraps every UDPv4 user transport of `qos` in the emulation; a QoS with builtin transports gets
/// one emulated UDPv4 transport in their place (no shared memory). Datagrams received while the
/// emulation runs are counted: linkEmulationCounters().
void applyLinkEmulation(const LinkEmulation& link, eprosima::fastdds::dds::DomainParticipantQos& qos);

/// RDOGM_DDS_LINK_EMULATION applied to `qos` when set; returns the spec applied ("" = none).
/// Throws DdsError on a malformed value.
std::string applyLinkEmulationFromEnvironment(eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Datagrams seen, dropped and delayed by every emulated transport of this process.
struct LinkEmulationCounters {
  std::uint64_t received = 0, dropped = 0, delayed = 0;
};
LinkEmulationCounters linkEmulationCounters();

}  // namespace rdogm::dds
