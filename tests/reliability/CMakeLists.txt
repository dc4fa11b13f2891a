# Reliability (docs/reliability.md): bad input at the process level, faults over DDS,
# soak. Domain ids 60-69.
if(TARGET dogm_node AND TARGET static_map_exporter AND TARGET dogm_sim AND TARGET dogm_eval
   AND TARGET dogm_bridge AND TARGET dogm_recorder AND TARGET dogm_convert)
  rdogm_add_gtest(test_reliability_bad_input SOURCES bad_input_test.cpp
    ENV RDOGM_TEST_DOMAIN=60 TIMEOUT 180)
  add_dependencies(test_reliability_bad_input dogm_node static_map_exporter dogm_sim dogm_eval
                   dogm_bridge dogm_recorder dogm_convert)
endif()

if(TARGET rdogm_dogm_core AND TARGET rdogm_dataset AND TARGET dogm_sim)
  rdogm_add_gtest(test_reliability_soak SOURCES soak_test.cpp
    LIBS rdogm_dogm_core rdogm_dataset TIMEOUT 300)
  add_dependencies(test_reliability_soak dogm_sim)
endif()

if(TARGET rdogm_dogm_core)
  rdogm_add_gtest(test_reliability_core_input SOURCES core_input_test.cpp LIBS rdogm_dogm_core)
endif()

if(TARGET dogm_node AND TARGET dogm_bridge AND TARGET dogm_sim AND TARGET static_map_exporter)
  rdogm_add_gtest(test_reliability_faults SOURCES faults_test.cpp
    LIBS rdogm_convert rdogm_dds rdogm_msgs ${OCTOMAP_LIBRARIES}
    ENV RDOGM_TEST_DOMAIN=61 TIMEOUT 300 LABELS integration)
  target_include_directories(test_reliability_faults PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  add_dependencies(test_reliability_faults dogm_node dogm_bridge dogm_sim static_map_exporter)
endif()
