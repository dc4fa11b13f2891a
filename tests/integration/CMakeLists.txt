# Components as processes over loopback DDS.
if(TARGET dogm_node AND TARGET dogm_bridge AND TARGET dogm_sim)
  rdogm_add_gtest(test_integration_dogm_node SOURCES dogm_node_test.cpp
    LIBS rdogm_pipeline rdogm_dataset rdogm_convert rdogm_dds rdogm_msgs
    ENV RDOGM_TEST_DOMAIN=40 TIMEOUT 300 LABELS integration)  # domains 40 and 41
  add_dependencies(test_integration_dogm_node dogm_node dogm_bridge dogm_sim)
endif()

if(TARGET dogm_recorder AND TARGET static_map_exporter AND TARGET dogm_eval)
  rdogm_add_gtest(test_integration_pipeline SOURCES pipeline_test.cpp
    LIBS rdogm_render nlohmann_json::nlohmann_json ${OCTOMAP_LIBRARIES}
    ENV RDOGM_TEST_DOMAIN=42 TIMEOUT 600 LABELS integration)
  target_include_directories(test_integration_pipeline PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  add_dependencies(test_integration_pipeline dogm_sim dogm_bridge dogm_node dogm_recorder
                   static_map_exporter dogm_eval)
endif()

# The pipeline across three hosts (network namespaces on a virtual switch, UDP, emulated 1 % loss
# and 2 ms delay): tests/integration/across_hosts.sh. Needs (namespace) root: ctest runs inside
# scripts/netns.sh. Serial: it measures whether the replay keeps real time.
if(TARGET dogm_recorder AND TARGET static_map_exporter AND TARGET dogm_bridge)
  add_test(NAME test_integration_across_hosts
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/across_hosts.sh ${CMAKE_BINARY_DIR}/bin
                   ${RDOGM_CONFIG_DIR} 90)
  set_tests_properties(test_integration_across_hosts PROPERTIES
    TIMEOUT 300 LABELS "integration;dds" RUN_SERIAL TRUE)
endif()
