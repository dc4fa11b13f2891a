# Shared pieces (components/common): the config reader, and the code defaults against the shipped
# config files.
rdogm_add_gtest(test_common_config SOURCES config_test.cpp
  LIBS rdogm_config rdogm_dogm_core rdogm_objects rdogm_static_map_core rdogm_dataset yaml-cpp)
