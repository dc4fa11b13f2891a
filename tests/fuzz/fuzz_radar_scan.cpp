// libFuzzer target: a rdogm_msgs/RadarScan sample as it arrives on rt/radar/scan (CDR bytes with
// the encapsulation header) → fastddsgen type support → convert::fromMsg → what dogm_node does
// with it (DogmFilter update, objects, snapshot and output messages) in both modes, twice (the
// second time 50 ms later, so the particles born by the first update are predicted and
// resampled). Contract: no crash, no sanitizer report, every snapshot valid.
#include <cstddef>
#include <cstdint>

#include "fuzz_core.hpp"
#include "fuzz_util.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static rdogm::fuzz::NodeCore radar_centric(rdogm::dogm::Mode::kRadarCentric);
  static rdogm::fuzz::NodeCore hsbof_rs(rdogm::dogm::Mode::kHsbofRs);

  rdogm_msgs::msg::RadarScan msg;
  if (!rdogm::fuzz::deserializeCdr<rdogm_msgs::msg::RadarScanPubSubType>(data, size, msg)) {
    return 0;
  }
  rdogm::RadarScanData scan;
  if (!rdogm::convert::fromMsg(msg, scan).empty()) return 0;  // refused with a reason
  for (rdogm::fuzz::NodeCore* core : {&radar_centric, &hsbof_rs}) {
    core->reset();
    rdogm::RadarScanData s = scan;
    core->process(s);
    s.timestamp_us += 50000;
    core->process(s);
  }
  return 0;
}
