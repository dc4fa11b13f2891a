# Static map exporter: a pure core (static cells of the DOGM grid into an OctoMap; no DDS) and a
# thin DDS node (static_map_exporter).
add_library(rdogm_static_map_core
  src/params.cpp
  src/atomic_file.cpp
  src/static_map_builder.cpp)
target_include_directories(rdogm_static_map_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(rdogm_static_map_core SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(rdogm_static_map_core PUBLIC rdogm_common rdogm_config ${OCTOMAP_LIBRARIES}
                      PRIVATE yaml-cpp)
target_compile_options(rdogm_static_map_core PRIVATE ${RDOGM_WARNINGS})
target_compile_features(rdogm_static_map_core PUBLIC cxx_std_17)

add_executable(static_map_exporter src/static_map_exporter_node.cpp)
target_link_libraries(static_map_exporter PRIVATE rdogm_static_map_core rdogm_dds rdogm_convert
                      rdogm_msgs CLI11::CLI11 Threads::Threads)
target_compile_options(static_map_exporter PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(static_map_exporter PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
