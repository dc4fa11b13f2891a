# The one road from a scan to objects (filter, object extraction, reset handling), used by
# dogm_node, dogm_eval and the benches. Pure core (no DDS).
add_library(rdogm_pipeline src/pipeline.cpp src/output_schedule.cpp)
target_include_directories(rdogm_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_pipeline PUBLIC rdogm_objects rdogm_dogm_core rdogm_common)
target_compile_options(rdogm_pipeline PRIVATE ${RDOGM_WARNINGS})
target_compile_features(rdogm_pipeline PUBLIC cxx_std_17)
