# Bridge side: the dogm_sim simulator and dogm_bridge over loopback DDS (a simulated sequence and a
# synthetic nuScenes scene).
if(TARGET hdf5::hdf5)
  set(_rdogm_test_hdf5 hdf5::hdf5)
else()
  set(_rdogm_test_hdf5 ${HDF5_C_LIBRARIES})
  include_directories(${HDF5_C_INCLUDE_DIRS})
endif()

if(TARGET rdogm_sim AND TARGET dogm_sim)
  rdogm_add_gtest(test_bridge_sim
    SOURCES sim_test.cpp
    LIBS rdogm_sim rdogm_dataset nlohmann_json::nlohmann_json
    TIMEOUT 600)
  add_dependencies(test_bridge_sim dogm_sim)
endif()

if(TARGET dogm_bridge AND TARGET dogm_sim)
  rdogm_add_gtest(test_bridge_loopback
    SOURCES bridge_loopback_test.cpp
    LIBS rdogm_dataset rdogm_convert rdogm_dds rdogm_msgs nlohmann_json::nlohmann_json
    ENV RDOGM_TEST_DOMAIN=20 TIMEOUT 180 LABELS dds)  # uses domains 20 and 21
  add_dependencies(test_bridge_loopback dogm_bridge dogm_sim)
endif()
