# DDS Security over loopback: the PKI made at test time with config/security/make_test_pki.sh
# (openssl), the components run with --secure. Domains 70-77 (docs/dds.md).
if(TARGET dogm_node AND TARGET dogm_bridge AND TARGET dogm_sim AND TARGET static_map_exporter
   AND TARGET dogm_recorder)
  rdogm_add_gtest(test_security SOURCES security_test.cpp
    LIBS rdogm_convert rdogm_dds rdogm_msgs nlohmann_json::nlohmann_json
    ENV RDOGM_TEST_DOMAIN=70 TIMEOUT 600 LABELS dds)
  add_dependencies(test_security dogm_node dogm_bridge dogm_sim static_map_exporter dogm_recorder)
endif()
