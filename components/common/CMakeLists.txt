# Plain data types shared by the cores (no DDS, no algorithm).
add_library(rdogm_common INTERFACE)
target_include_directories(rdogm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(rdogm_common INTERFACE cxx_std_17)
