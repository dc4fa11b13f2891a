# dogm_sim: radar scenario simulator writing the RadarScenes layout plus exact ground truth.
add_library(rdogm_sim
  src/sim_config.cpp
  src/world.cpp
  src/radar_model.cpp
  src/simulator.cpp)
target_include_directories(rdogm_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_sim PUBLIC rdogm_dataset rdogm_common PRIVATE rdogm_config yaml-cpp)
target_compile_options(rdogm_sim PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(rdogm_sim PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")

add_executable(dogm_sim src/dogm_sim_main.cpp)
target_link_libraries(dogm_sim PRIVATE rdogm_sim CLI11::CLI11)
target_compile_options(dogm_sim PRIVATE ${RDOGM_WARNINGS})
