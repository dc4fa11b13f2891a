# Converters between core types and DDS messages: the one place per message family.
add_library(rdogm_convert src/convert.cpp src/ros2_input.cpp)
target_include_directories(rdogm_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_convert PUBLIC rdogm_common rdogm_msgs)
# -fno-trapping-math lets the per-cell grid conversions (a million cells per DynamicGrid) vectorise;
# it changes no value (nothing here reads floating-point exception flags).
target_compile_options(rdogm_convert PRIVATE ${RDOGM_WARNINGS} -fno-trapping-math)
