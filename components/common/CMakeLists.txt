# Plain data types, frame math and the random generator shared by the cores (header only, no DDS,
# no algorithm), and the one config reader (rdogm_config).
add_library(rdogm_common INTERFACE)
target_include_directories(rdogm_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(rdogm_common INTERFACE cxx_std_17)

add_library(rdogm_config src/config.cpp)
target_link_libraries(rdogm_config PUBLIC rdogm_common yaml-cpp)
target_compile_options(rdogm_config PRIVATE ${RDOGM_WARNINGS})
set_target_properties(rdogm_config PROPERTIES POSITION_INDEPENDENT_CODE ON)
