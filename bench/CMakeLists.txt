# Benchmarks, never run by ctest as timings (docs/performance.md): dogm_bench (Google Benchmark,
# the filter and the pipeline in-process) and dogm_wire_bench (wire/: over loopback Fast DDS).
find_package(benchmark REQUIRED)
add_executable(dogm_bench dogm_bench.cpp)
target_link_libraries(dogm_bench PRIVATE rdogm_pipeline rdogm_dogm_core benchmark::benchmark)
target_compile_options(dogm_bench PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_bench PRIVATE
  RDOGM_BENCH_CONFIG="${PROJECT_SOURCE_DIR}/config/dogm.yaml"
  RDOGM_BENCH_OBJECTS_CONFIG="${PROJECT_SOURCE_DIR}/config/objects.yaml")

add_subdirectory(wire)
