# ROS 2 interop: input converters and bridge core, golden bytes of the ROS 2 types, and
# cross-vendor pipeline tests with Cyclone DDS peers standing in for ROS 2 nodes (domains 50-59).
rdogm_add_gtest(test_ros2_golden_bytes SOURCES golden_bytes_ros2_test.cpp LIBS rdogm_msgs)
if(TARGET rdogm_ros2_input)
  rdogm_add_gtest(test_ros2_input SOURCES ros2_input_test.cpp LIBS rdogm_ros2_input rdogm_convert)
endif()

if(RDOGM_CYCLONE_TESTS AND TARGET dogm_bridge AND TARGET dogm_node AND TARGET dogm_sim)
  find_package(CycloneDDS REQUIRED)
  set(IDL_ROOT ${CMAKE_SOURCE_DIR}/idl)
  set(_ros2_idl
    builtin_interfaces/msg/Time std_msgs/msg/Header
    geometry_msgs/msg/Point geometry_msgs/msg/Quaternion geometry_msgs/msg/Pose
    geometry_msgs/msg/PoseWithCovariance geometry_msgs/msg/Vector3 geometry_msgs/msg/Twist
    geometry_msgs/msg/TwistWithCovariance nav_msgs/msg/Odometry
    nav_msgs/msg/MapMetaData nav_msgs/msg/OccupancyGrid
    sensor_msgs/msg/PointField sensor_msgs/msg/PointCloud2
    radar_msgs/msg/RadarReturn radar_msgs/msg/RadarScan octomap_msgs/msg/Octomap
    builtin_interfaces/msg/Duration std_msgs/msg/ColorRGBA sensor_msgs/msg/CompressedImage
    visualization_msgs/msg/UVCoordinate visualization_msgs/msg/MeshFile
    visualization_msgs/msg/Marker visualization_msgs/msg/MarkerArray)
  set(_ros2_idl_files)
  foreach(f ${_ros2_idl})
    list(APPEND _ros2_idl_files ${IDL_ROOT}/${f}.idl)
  endforeach()
  idlc_generate(TARGET cyclone_ros2_types
    FILES ${_ros2_idl_files}
    BASE_DIR ${IDL_ROOT}
    INCLUDES ${IDL_ROOT}
    FEATURES case-sensitive
    DEFAULT_EXTENSIBILITY final)

  add_executable(cyclone_radar_publisher cyclone_radar_publisher.cpp)
  target_link_libraries(cyclone_radar_publisher PRIVATE cyclone_ros2_types CycloneDDS::ddsc
                        rdogm_dataset)
  add_executable(cyclone_ros2_subscriber cyclone_ros2_subscriber.cpp)
  target_link_libraries(cyclone_ros2_subscriber PRIVATE cyclone_ros2_types CycloneDDS::ddsc)
  foreach(t cyclone_radar_publisher cyclone_ros2_subscriber)
    target_compile_options(${t} PRIVATE ${RDOGM_WARNINGS})
    set_target_properties(${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  endforeach()

  rdogm_add_gtest(test_ros2_cyclone_pipeline SOURCES cyclone_pipeline_test.cpp
                  LIBS rdogm_dataset rdogm_dds rdogm_convert rdogm_msgs
                  ENV RDOGM_TEST_DOMAIN=50 TIMEOUT 300 LABELS dds)  # uses domains 50, 51, 52
  target_compile_definitions(test_ros2_cyclone_pipeline PRIVATE
    RDOGM_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/tests")
  add_dependencies(test_ros2_cyclone_pipeline cyclone_radar_publisher cyclone_ros2_subscriber
                   dogm_bridge dogm_node dogm_sim)
  if(TARGET static_map_exporter)  # the Octomap check runs only with the exporter in the build
    add_dependencies(test_ros2_cyclone_pipeline static_map_exporter)
    target_compile_definitions(test_ros2_cyclone_pipeline PRIVATE RDOGM_TEST_WITH_EXPORTER=1)
  endif()
endif()
