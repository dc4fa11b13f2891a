# RadarScenes-layout reader and writer (pure: no DDS). Used by dogm_sim, dogm_bridge and dogm_eval.
add_library(rdogm_radarscenes
  src/geometry.cpp
  src/h5_util.cpp
  src/dataset.cpp
  src/sequence_reader.cpp
  src/writer.cpp
  src/objects_gt.cpp)
target_include_directories(rdogm_radarscenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_radarscenes PUBLIC rdogm_common PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
if(TARGET hdf5::hdf5)
  target_link_libraries(rdogm_radarscenes PRIVATE hdf5::hdf5)
else()
  target_include_directories(rdogm_radarscenes PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_link_libraries(rdogm_radarscenes PRIVATE ${HDF5_C_LIBRARIES})
endif()
target_compile_options(rdogm_radarscenes PRIVATE ${RDOGM_WARNINGS})
set_target_properties(rdogm_radarscenes PROPERTIES POSITION_INDEPENDENT_CODE ON)
