# DDS foundation tests. Each test binary that opens a participant has its own domain id.
rdogm_add_gtest(test_dds_golden_bytes SOURCES golden_bytes_test.cpp LIBS rdogm_msgs)
rdogm_add_gtest(test_dds_roundtrip SOURCES roundtrip_test.cpp LIBS rdogm_dds rdogm_msgs
                ENV RDOGM_TEST_DOMAIN=11 TIMEOUT 120 LABELS dds)
