// dogm_convert: writes a nuScenes scene's radar data as a RadarScenes-layout dataset (sensors.json,
// sequences.json, <scene>/radar_data.h5, scenes.json, optionally objects_gt.csv), so that every
// tool that reads that layout (dogm_bridge --sequence, dogm_recorder, scripts/pipeline.sh) reads
// the scene. docs/nuscenes_io.md.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "rdogm/common/config.hpp"
#include "rdogm/dataset/nuscenes.hpp"

#ifndef RDOGM_CONFIG_DIR
#define RDOGM_CONFIG_DIR "config"
#endif

namespace {

std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "dogm_convert: a nuScenes scene's radar scans, odometry and moving-object labels as a "
      "RadarScenes-layout dataset"};
  std::string root, scene_name, out, config;
  bool boxes_gt = false, key_frames = false;
  app.add_option("--nuscenes", root, "nuScenes root (the folder holding v1.0-*/)")->required();
  app.add_option("--scene", scene_name, "scene name, e.g. scene-0916")->required();
  app.add_option("--out", out, "output dataset folder")->required();
  app.add_option("--config", config,
                 "nuScenes reader options (default config/nuscenes_reader.yaml)");
  app.add_flag("--boxes-gt", boxes_gt,
               "also write <scene>/objects_gt.csv: every moving box at every scan time");
  app.add_flag("--key-frames", key_frames, "key frames only, even where the scene has sweeps");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "dogm_convert: %s\n", oneLine(e.what()).c_str());
    return 2;
  }
  try {
    rdogm::dataset::NuScenesOptions options = rdogm::dataset::NuScenesOptions::fromYaml(
        config.empty() ? rdogm::config::shippedConfigDir(RDOGM_CONFIG_DIR) + "/nuscenes_reader.yaml"
                       : config);
    if (key_frames) options.use_sweeps = false;
    rdogm::dataset::NuScenesScene scene =
        rdogm::dataset::NuScenesScene::open(root, scene_name, options);
    const rdogm::dataset::NuScenesConversion c =
        rdogm::dataset::convertNuScenesScene(scene, out, boxes_gt);
    std::fprintf(stderr, "dogm_convert: %s (%s): %zu scans, %llu detections", scene_name.c_str(),
                 scene.sweeps() ? "sweeps" : "key frames only", c.scans,
                 static_cast<unsigned long long>(c.rows));
    if (boxes_gt) std::fprintf(stderr, ", %zu ground-truth rows", c.gt_rows);
    std::fprintf(stderr, " -> %s\ndogm_convert: %s\n", c.sequence_dir.c_str(),
                 scene.stats().summary().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dogm_convert: %s\n", oneLine(e.what()).c_str());
    return 2;
  }
}
