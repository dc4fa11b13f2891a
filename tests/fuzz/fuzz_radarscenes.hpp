// The RadarScenes-layout side of the file fuzz targets: a small valid dataset (the seeds of
// tests/fuzz/corpus, from dogm_sim) in a scratch directory, one of whose files each run replaces
// with the fuzz input, and the reading that dogm_eval and dogm_bridge do on it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/format_error.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"

namespace rdogm::fuzz {

/// The files of the dataset a run may replace.
enum class DatasetFile { kSensors, kSequences, kScenes, kHdf5 };

class DatasetFixture {
 public:
  DatasetFixture() {
    const fs::path json = fs::path(RDOGM_FUZZ_CORPUS_DIR) / "radarscenes_json";
    const fs::path h5 = fs::path(RDOGM_FUZZ_CORPUS_DIR) / "radarscenes_hdf5";
    original_[0] = readFile(json / "sensors.json");
    original_[1] = readFile(json / "sequences.json");
    original_[2] = readFile(json / "scenes.json");
    original_[3] = readFile(h5 / "radar_data.h5");
    fs::create_directories(dir_.path() / "sequence_1");
    for (int i = 0; i < 4; ++i) restore(static_cast<DatasetFile>(i));
  }

  /// Replaces one file by `data` (the others are the seeds again).
  void set(DatasetFile which, const std::uint8_t* data, std::size_t size) {
    for (int i = 0; i < 4; ++i) {
      if (dirty_[i] && i != static_cast<int>(which)) restore(static_cast<DatasetFile>(i));
    }
    writeFile(path(which), data, size);
    dirty_[static_cast<int>(which)] = true;
  }

  /// Opens the dataset and reads sequence_1 to its end, then once more after rewind() (what
  /// dogm_eval and dogm_bridge --loop do), handing every scan of the first pass to `on_scan`. A
  /// FormatError is the documented refusal; anything else escapes and is a finding.
  void readAll(const std::function<void(const radarscenes::ScanRecord&)>& on_scan = {}) {
    try {
      const radarscenes::Dataset dataset = radarscenes::Dataset::open(dir_.path().string());
      for (const auto& name : dataset.sequenceNames("all")) {
        (void)dataset.category(name);
        (void)dataset.sequenceDir(name);
      }
      radarscenes::SequenceReader reader = radarscenes::SequenceReader::open(dataset, "sequence_1");
      radarscenes::ScanRecord record;
      for (int pass = 0; pass < 2; ++pass) {
        std::size_t n = 0;
        while (reader.next(record)) {
          if (record.labels.size() != record.scan.detections.size()) {
            finding("labels and detections differ in number");
          }
          if (pass == 0 && on_scan) on_scan(record);
          ++n;
        }
        if (n != reader.stats().scans) finding("scans delivered differ from stats().scans");
        (void)reader.stats().summary();
        reader.rewind();
      }
      if (!reader.odometry().empty()) (void)reader.egoAt(reader.odometry().front().timestamp_us);
    } catch (const radarscenes::FormatError& e) {
      if (std::string(e.what()).find('\n') != std::string::npos) {
        finding(std::string("FormatError message of more than one line: ") + e.what());
      }
    }
  }

 private:
  fs::path path(DatasetFile which) const {
    switch (which) {
      case DatasetFile::kSensors:
        return dir_.path() / "sensors.json";
      case DatasetFile::kSequences:
        return dir_.path() / "sequences.json";
      case DatasetFile::kScenes:
        return dir_.path() / "sequence_1" / "scenes.json";
      case DatasetFile::kHdf5:
        return dir_.path() / "sequence_1" / "radar_data.h5";
    }
    return {};
  }
  void restore(DatasetFile which) {
    const auto& bytes = original_[static_cast<int>(which)];
    writeFile(path(which), bytes.data(), bytes.size());
    dirty_[static_cast<int>(which)] = false;
  }

  ScratchDir dir_;
  std::vector<std::uint8_t> original_[4];
  bool dirty_[4] = {false, false, false, false};
};

}  // namespace rdogm::fuzz
