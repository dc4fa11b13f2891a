# Evaluation (paper Tables I and II, nuScenes centre-distance AP, objects.csv, ground truth from point
# labels) and HDBSCAN* clustering. Both libraries are pure: no DDS, no dependency on the DOGM filter.

# --- rdogm_hdbscan: HDBSCAN* and 2-D geometry helpers (used by the DOGM object extractor and eval) ---
add_library(rdogm_hdbscan
  hdbscan/src/hdbscan.cpp
  hdbscan/src/oriented_box.cpp)
target_include_directories(rdogm_hdbscan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/hdbscan/include)
target_compile_features(rdogm_hdbscan PUBLIC cxx_std_17)
target_compile_options(rdogm_hdbscan PRIVATE ${RDOGM_WARNINGS})
set_target_properties(rdogm_hdbscan PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TARGET nanoflann::nanoflann)
  target_link_libraries(rdogm_hdbscan PRIVATE nanoflann::nanoflann)
else()
  find_path(RDOGM_NANOFLANN_INCLUDE_DIR nanoflann.hpp PATHS /usr/include REQUIRED)
  target_include_directories(rdogm_hdbscan PRIVATE ${RDOGM_NANOFLANN_INCLUDE_DIR})
endif()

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
target_link_libraries(rdogm_eval PUBLIC rdogm_common rdogm_hdbscan nlohmann_json::nlohmann_json)
target_compile_options(rdogm_eval PRIVATE ${RDOGM_WARNINGS})
set_target_properties(rdogm_eval PROPERTIES POSITION_INDEPENDENT_CODE ON)

# --- dogm_eval: the offline evaluation tool (in-process DOGM, no DDS) ---
if(TARGET rdogm_objects AND TARGET rdogm_render)
  add_executable(dogm_eval tools/dogm_eval_main.cpp)
  target_link_libraries(dogm_eval PRIVATE rdogm_eval rdogm_objects rdogm_dogm_core rdogm_render
                                          rdogm_radarscenes CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_options(dogm_eval PRIVATE ${RDOGM_WARNINGS})
  target_compile_definitions(dogm_eval PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
endif()
