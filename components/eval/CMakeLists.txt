# Evaluation (paper Tables I and II, nuScenes centre-distance AP, objects.csv, ground truth from point
# labels). Pure: no DDS, no dependency on the DOGM filter.

# --- rdogm_eval: metrics, report, objects.csv, ground truth windows ---
add_library(rdogm_eval
  src/center_distance_ap.cpp
  src/matching.cpp
  src/evaluator.cpp
  src/metrics_json.cpp
  src/report.cpp
  src/objects_csv.cpp
  src/gt_window.cpp)
target_include_directories(rdogm_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_eval PUBLIC rdogm_common rdogm_cluster nlohmann_json::nlohmann_json)
target_compile_options(rdogm_eval PRIVATE ${RDOGM_WARNINGS})
set_target_properties(rdogm_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- dogm_eval: the offline evaluation tool (in-process DOGM, no DDS) ---
if(TARGET rdogm_objects AND TARGET rdogm_render)
  add_executable(dogm_eval tools/dogm_eval_main.cpp)
  target_link_libraries(dogm_eval PRIVATE rdogm_eval rdogm_pipeline rdogm_render
                                          rdogm_dataset CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(dogm_eval PRIVATE ${RDOGM_WARNINGS})
  target_compile_definitions(dogm_eval PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
endif()
