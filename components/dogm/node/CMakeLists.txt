# dogm_node: the thin DDS node over the DOGM core.
add_executable(dogm_node src/dogm_node_main.cpp)
target_link_libraries(dogm_node PRIVATE rdogm_dogm_core rdogm_objects rdogm_convert rdogm_dds CLI11::CLI11)
target_compile_options(dogm_node PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_node PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
