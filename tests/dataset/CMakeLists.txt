# Dataset readers and writers (components/dataset): the RadarScenes layout, the nuScenes radar PCD
# and scene reader.
if(TARGET hdf5::hdf5)
  set(_rdogm_test_hdf5 hdf5::hdf5)
else()
  set(_rdogm_test_hdf5 ${HDF5_C_LIBRARIES})
  include_directories(${HDF5_C_INCLUDE_DIRS})
endif()

if(TARGET rdogm_dataset)
  rdogm_add_gtest(test_dataset_radarscenes_golden
    SOURCES radarscenes_golden_test.cpp
    LIBS rdogm_dataset)
  rdogm_add_gtest(test_dataset_radarscenes_io
    SOURCES radarscenes_io_test.cpp
    LIBS rdogm_dataset ${_rdogm_test_hdf5} nlohmann_json::nlohmann_json)
  rdogm_add_gtest(test_dataset_radar_pcd
    SOURCES radar_pcd_test.cpp
    LIBS rdogm_dataset)
  rdogm_add_gtest(test_dataset_nuscenes
    SOURCES nuscenes_test.cpp
    LIBS rdogm_dataset nlohmann_json::nlohmann_json)
endif()

