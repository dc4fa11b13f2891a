# DDS foundation tests. Each test binary that opens a participant has its own domain id.
rdogm_add_gtest(test_dds_golden_bytes SOURCES golden_bytes_test.cpp LIBS rdogm_msgs)
rdogm_add_gtest(test_dds_roundtrip SOURCES roundtrip_test.cpp LIBS rdogm_dds rdogm_msgs
                ENV RDOGM_TEST_DOMAIN=11 TIMEOUT 120 LABELS dds)
rdogm_add_gtest(test_dds_grid_stream SOURCES grid_stream_test.cpp LIBS rdogm_dds rdogm_msgs
                ENV RDOGM_TEST_DOMAIN=12 TIMEOUT 180 LABELS dds)  # uses domains 12 and 13
rdogm_add_gtest(test_dds_late_joiner SOURCES late_joiner_test.cpp LIBS rdogm_dds rdogm_msgs
                ENV RDOGM_TEST_DOMAIN=14 TIMEOUT 60 LABELS dds)

# Cross-vendor test: a Cyclone DDS peer built from the same ROS IDL with idlc.
if(RDOGM_CYCLONE_TESTS)
  find_package(CycloneDDS REQUIRED)
  set(IDL_ROOT ${CMAKE_SOURCE_DIR}/idl)
  idlc_generate(TARGET cyclone_ros_types
    FILES ${IDL_ROOT}/builtin_interfaces/msg/Time.idl ${IDL_ROOT}/std_msgs/msg/Header.idl
          ${IDL_ROOT}/geometry_msgs/msg/Point.idl ${IDL_ROOT}/geometry_msgs/msg/Quaternion.idl
          ${IDL_ROOT}/geometry_msgs/msg/Pose.idl ${IDL_ROOT}/nav_msgs/msg/MapMetaData.idl
          ${IDL_ROOT}/nav_msgs/msg/OccupancyGrid.idl
    BASE_DIR ${IDL_ROOT}
    INCLUDES ${IDL_ROOT}
    FEATURES case-sensitive
    DEFAULT_EXTENSIBILITY final)
  add_executable(cyclone_occupancy_reader cyclone_occupancy_reader.cpp)
  target_link_libraries(cyclone_occupancy_reader PRIVATE cyclone_ros_types CycloneDDS::ddsc)
  set_target_properties(cyclone_occupancy_reader PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  rdogm_add_gtest(test_dds_cyclone_interop SOURCES cyclone_interop_test.cpp
                  LIBS rdogm_dds rdogm_msgs ENV RDOGM_TEST_DOMAIN=15 TIMEOUT 60 LABELS dds)
  target_compile_definitions(test_dds_cyclone_interop PRIVATE
    RDOGM_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/tests")
  add_dependencies(test_dds_cyclone_interop cyclone_occupancy_reader)
endif()
rdogm_add_gtest(test_dds_link_emulation SOURCES link_emulation_test.cpp LIBS rdogm_dds rdogm_msgs
                ENV RDOGM_TEST_DOMAIN=16 TIMEOUT 120 LABELS dds)
