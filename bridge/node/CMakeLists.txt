# dogm_bridge: the thin DDS node over the RadarScenes-layout reader (replay) and over the ROS 2
# input core (--ros2-input).
# Core of the ROS 2 input (no DDS, no message type): sensors config, odometry buffer, scan
# assembly from the plain points and ego samples of rdogm/common/radar_input.hpp.
add_library(rdogm_ros2_input src/ros2_input.cpp)
target_include_directories(rdogm_ros2_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_ros2_input PUBLIC rdogm_common rdogm_config
                      PRIVATE rdogm_dataset yaml-cpp)
target_compile_options(rdogm_ros2_input PRIVATE ${RDOGM_WARNINGS})

add_executable(dogm_bridge src/dogm_bridge_main.cpp src/ros2_input_node.cpp)
target_include_directories(dogm_bridge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dogm_bridge PRIVATE rdogm_ros2_input rdogm_dataset rdogm_convert
                      rdogm_dds CLI11::CLI11)
target_compile_options(dogm_bridge PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_bridge PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
