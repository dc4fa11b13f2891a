# HDBSCAN* and the oriented box of a point set: the clustering that turns particles into objects
# (run inside dogm_node and dogm_eval) and the box rule of the evaluation. Pure: no DDS, no filter.
add_library(rdogm_cluster
  src/hdbscan.cpp
  src/oriented_box.cpp)
target_include_directories(rdogm_cluster PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(rdogm_cluster PUBLIC cxx_std_17)
target_compile_options(rdogm_cluster PRIVATE ${RDOGM_WARNINGS})
set_target_properties(rdogm_cluster PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TARGET nanoflann::nanoflann)
  target_link_libraries(rdogm_cluster PRIVATE nanoflann::nanoflann)
else()
  find_path(RDOGM_NANOFLANN_INCLUDE_DIR nanoflann.hpp PATHS /usr/include REQUIRED)
  target_include_directories(rdogm_cluster PRIVATE ${RDOGM_NANOFLANN_INCLUDE_DIR})
endif()
