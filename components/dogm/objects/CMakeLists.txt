# Objects from the grid: HDBSCAN* over the particles of dynamic cells, oriented boxes, class rule,
# frame-to-frame association. Pure core (no DDS).
add_library(rdogm_objects
  src/object_params.cpp
  src/object_classifier.cpp
  src/object_extractor.cpp)
target_include_directories(rdogm_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_objects PUBLIC rdogm_dogm_core rdogm_cluster rdogm_common rdogm_config PRIVATE yaml-cpp)
target_compile_options(rdogm_objects PRIVATE ${RDOGM_WARNINGS})
target_compile_features(rdogm_objects PUBLIC cxx_std_17)
