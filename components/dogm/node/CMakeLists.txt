# dogm_node: the thin DDS node over the DOGM pipeline.
add_executable(dogm_node src/dogm_node_main.cpp src/dogm_node.cpp)
target_link_libraries(dogm_node PRIVATE rdogm_pipeline rdogm_convert rdogm_dds CLI11::CLI11)
target_compile_options(dogm_node PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_node PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
