// libFuzzer target: the RadarScenes-layout HDF5 reader. The input is a whole radar_data.h5; the
// JSON files around it are the seed dataset's (tests/fuzz/corpus/radarscenes_json, whose
// scenes.json indexes the rows of the seed radar_data.h5). HDF5 reads from files, so the input is
// written to a scratch file (in /dev/shm) every run. Then the dataset is opened and sequence_1
// read to its end twice, every scan
// going through the DOGM core as in dogm_eval (small grid). Contract: a FormatError (one line) or
// success; no other exception, no crash, no sanitizer report.
#include <cstddef>
#include <cstdint>

#include "fuzz_core.hpp"
#include "fuzz_radarscenes.hpp"

// HDF5 sizes its metadata buffers from the (corrupt) file and handles a failed malloc as an
// error, which the reader turns into a FormatError; without this, ASan reports any allocation
// above its limit (e.g. 2^56 bytes asked for inside H5C_protect) instead of returning NULL as the
// C library does.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static rdogm::fuzz::DatasetFixture fixture;
  static rdogm::fuzz::NodeCore core(rdogm::dogm::Mode::kRadarCentric);
  fixture.set(rdogm::fuzz::DatasetFile::kHdf5, data, size);
  core.reset();
  fixture.readAll([](const rdogm::radarscenes::ScanRecord& r) { core.process(r.scan); });
  return 0;
}
