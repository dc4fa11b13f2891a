# DOGM core tests: equations and units, then behaviour of the whole filter.
rdogm_add_gtest(test_dogm_units SOURCES test_dogm_units.cpp LIBS rdogm_dogm_core yaml-cpp)
target_include_directories(test_dogm_units PRIVATE ${PROJECT_SOURCE_DIR}/components/dogm/src)
rdogm_add_gtest(test_dogm_filter SOURCES test_dogm_filter.cpp LIBS rdogm_dogm_core)
rdogm_add_gtest(test_dogm_alloc SOURCES test_dogm_alloc.cpp LIBS rdogm_dogm_core)
target_include_directories(test_dogm_alloc PRIVATE ${PROJECT_SOURCE_DIR}/bench)

# dogm_state_hash: hash of the filter state over deterministic input (the dogm_bench scene or a
# dataset); a tool, not a test: speed work must leave its output unchanged (docs/performance.md).
if(TARGET rdogm_dataset)
  add_executable(dogm_state_hash dogm_state_hash.cpp)
  target_include_directories(dogm_state_hash PRIVATE ${PROJECT_SOURCE_DIR}/bench)
  target_link_libraries(dogm_state_hash PRIVATE rdogm_dogm_core rdogm_dataset)
  target_compile_options(dogm_state_hash PRIVATE ${RDOGM_WARNINGS})
  target_compile_definitions(dogm_state_hash PRIVATE
    RDOGM_HASH_CONFIG="${PROJECT_SOURCE_DIR}/config/dogm.yaml")
endif()

# The pipeline (filter + object extraction + reset rule) over simulated scans.
if(TARGET rdogm_sim AND TARGET rdogm_pipeline)
  rdogm_add_gtest(test_dogm_pipeline SOURCES test_pipeline.cpp
    LIBS rdogm_pipeline rdogm_sim rdogm_dataset TIMEOUT 600)
endif()
