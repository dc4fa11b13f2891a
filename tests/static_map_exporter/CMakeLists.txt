# Static map exporter: core tests (no DDS), the crash-safety test, and loopback DDS tests that run
# the real static_map_exporter binary (domains 30-39).
rdogm_add_gtest(test_static_map_builder SOURCES static_map_builder_test.cpp
                LIBS rdogm_static_map_core yaml-cpp TIMEOUT 300)
rdogm_add_gtest(test_static_map_kill_during_save SOURCES kill_during_save_test.cpp
                LIBS rdogm_static_map_core TIMEOUT 300)
rdogm_add_gtest(test_static_map_exporter_dds SOURCES exporter_dds_test.cpp
                LIBS rdogm_static_map_core rdogm_dds rdogm_convert rdogm_msgs
                ENV RDOGM_TEST_DOMAIN=30 TIMEOUT 180 LABELS dds)  # uses domains 30 and 31
add_dependencies(test_static_map_exporter_dds static_map_exporter)
