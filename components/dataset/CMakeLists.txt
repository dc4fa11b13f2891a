# Dataset readers and writers (pure: no DDS): the RadarScenes layout and the nuScenes radar PCD
# parser. Used by dogm_sim, dogm_bridge, dogm_eval and the recorder.
add_library(rdogm_dataset
  src/geometry.cpp
  src/h5_util.cpp
  src/dataset.cpp
  src/sequence_reader.cpp
  src/writer.cpp
  src/objects_gt.cpp
  src/radar_pcd.cpp
  src/nuscenes.cpp)
target_include_directories(rdogm_dataset PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_dataset PUBLIC rdogm_common PUBLIC rdogm_config PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
if(TARGET hdf5::hdf5)
  target_link_libraries(rdogm_dataset PRIVATE hdf5::hdf5)
else()
  target_include_directories(rdogm_dataset PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(rdogm_dataset PRIVATE ${HDF5_C_LIBRARIES})
endif()
target_compile_options(rdogm_dataset PRIVATE ${RDOGM_WARNINGS})
set_target_properties(rdogm_dataset PROPERTIES POSITION_INDEPENDENT_CODE ON)

# dogm_convert: a nuScenes scene as a RadarScenes-layout dataset.
add_executable(dogm_convert tools/dogm_convert_main.cpp)
target_link_libraries(dogm_convert PRIVATE rdogm_dataset rdogm_config CLI11::CLI11)
target_compile_options(dogm_convert PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_convert PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
