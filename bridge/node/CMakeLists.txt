# dogm_bridge: the thin DDS node over the RadarScenes-layout reader.
add_executable(dogm_bridge src/dogm_bridge_main.cpp)
target_link_libraries(dogm_bridge PRIVATE rdogm_radarscenes rdogm_convert rdogm_dds CLI11::CLI11)
target_compile_options(dogm_bridge PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_bridge PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
