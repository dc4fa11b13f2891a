// libFuzzer target: the RadarScenes-layout JSON readers. The input is one JSON file; it replaces
// sequence_1/scenes.json when it is an object with "scenes", sequences.json when it has
// "sequences", and sensors.json otherwise (input that is not JSON replaces the file chosen by its
// first byte, so every reader sees broken syntax too). The rest of the dataset is the seed
// dataset of tests/fuzz/corpus. Then the dataset is opened and sequence_1 read to its end twice,
// every scan going through the DOGM core as in dogm_eval (small grid). Contract: a FormatError (one
// line) or success; no other exception, no crash, no sanitizer report.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "fuzz_core.hpp"
#include "fuzz_radarscenes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static rdogm::fuzz::DatasetFixture fixture;
  static rdogm::fuzz::NodeCore core(rdogm::dogm::Mode::kRadarCentric);
  using rdogm::fuzz::DatasetFile;
  DatasetFile which = DatasetFile::kSensors;
  const auto json = nlohmann::json::parse(data, data + size, nullptr, false);
  if (json.is_discarded()) {
    const int k = size > 0 ? data[0] % 3 : 0;
    which = k == 0   ? DatasetFile::kSensors
            : k == 1 ? DatasetFile::kSequences
                     : DatasetFile::kScenes;
  } else if (json.is_object() && json.contains("scenes")) {
    which = DatasetFile::kScenes;
  } else if (json.is_object() && json.contains("sequences")) {
    which = DatasetFile::kSequences;
  }
  fixture.set(which, data, size);
  core.reset();
  fixture.readAll([](const rdogm::radarscenes::ScanRecord& r) { core.process(r.scan); });
  return 0;
}
