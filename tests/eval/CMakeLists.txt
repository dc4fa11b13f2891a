# Evaluation library (components/eval).
rdogm_add_gtest(eval_metrics_test
  SOURCES metrics_test.cpp
  LIBS rdogm_eval)
rdogm_add_gtest(eval_io_test
  SOURCES io_test.cpp
  LIBS rdogm_eval)

# dogm_eval end to end: simulates a crossing_vehicle dataset with dogm_sim and runs the tool; runs
# it and dogm_convert on a synthetic nuScenes root (tests/common/nuscenes_root.hpp).
if(TARGET dogm_eval AND TARGET dogm_sim AND TARGET dogm_convert)
  rdogm_add_gtest(eval_tool_test
    SOURCES dogm_eval_test.cpp
    LIBS rdogm_eval rdogm_dataset rdogm_render nlohmann_json::nlohmann_json
    TIMEOUT 600
    LABELS eval_tool)
  add_dependencies(eval_tool_test dogm_eval dogm_sim dogm_convert)
endif()
