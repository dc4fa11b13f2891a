# The recorder: a pure core (ground truth, metrics, report, frames) and a thin DDS node.
add_library(rdogm_recorder_core src/recorder_core.cpp)
target_include_directories(rdogm_recorder_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_recorder_core PUBLIC rdogm_eval rdogm_dataset rdogm_render rdogm_common)
target_compile_options(rdogm_recorder_core PRIVATE ${RDOGM_WARNINGS})

add_executable(dogm_recorder src/dogm_recorder_main.cpp)
target_link_libraries(dogm_recorder PRIVATE rdogm_recorder_core rdogm_convert rdogm_dds CLI11::CLI11)
target_compile_options(dogm_recorder PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_recorder PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
