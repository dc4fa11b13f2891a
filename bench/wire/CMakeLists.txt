# dogm_wire_bench: RadarScan -> dogm_node -> DynamicGrid latency over
# loopback Fast DDS, with the occupancy and OctoMap views, shared memory vs UDP. A benchmark
# program, not a timed test; the smoke test below checks delivery and that latencies are reported.
if(NOT RDOGM_BUILD_BENCH OR NOT TARGET dogm_node)
  return()
endif()

add_executable(dogm_wire_bench dogm_wire_bench.cpp synthetic_scene.cpp)
target_link_libraries(dogm_wire_bench PRIVATE rdogm_dataset rdogm_convert rdogm_dds rdogm_msgs rdogm_pipeline
                      nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
target_compile_options(dogm_wire_bench PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(dogm_wire_bench PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}"
                           RDOGM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# It starts these processes (from its own bin folder).
add_dependencies(dogm_wire_bench dogm_node static_map_exporter dogm_sim dogm_recorder)

# Smoke test: 3 s per transport with the views on; asserts zero loss and reported latencies (the
# exit code), never a time. Domain 80 (docs/dds.md); ctest runs inside scripts/netns.sh.
if(RDOGM_BUILD_TESTS)
  add_test(NAME test_dogm_wire_bench_smoke
           COMMAND dogm_wire_bench --duration 3 --warmup 0 --transports shm,udp --views on
                   --domain 80 --json ${CMAKE_BINARY_DIR}/tests/dogm_wire_bench_smoke.json)
  set_tests_properties(test_dogm_wire_bench_smoke PROPERTIES
    TIMEOUT 180 LABELS dds RUN_SERIAL TRUE)
endif()
