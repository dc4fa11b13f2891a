# libFuzzer targets (docs/reliability.md, "Fuzzing"): only with -DRDOGM_FUZZ=ON and clang, which
# also compiles every project library with -fsanitize=fuzzer-no-link,address,undefined (top-level
# CMakeLists.txt). The executables land in <build>/fuzz; `cmake --build <build> --target fuzz`
# builds just them. Seeds: corpus/<target>/ (tests/fuzz/make_corpus.sh).
set(RDOGM_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

function(rdogm_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${RDOGM_WARNINGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE
    RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}"
    RDOGM_FUZZ_CORPUS_DIR="${RDOGM_FUZZ_CORPUS_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

rdogm_add_fuzzer(fuzz_radarscenes_json rdogm_dataset rdogm_convert rdogm_objects
                 rdogm_dogm_core nlohmann_json::nlohmann_json)
rdogm_add_fuzzer(fuzz_radarscenes_hdf5 rdogm_dataset rdogm_convert rdogm_objects
                 rdogm_dogm_core)
rdogm_add_fuzzer(fuzz_ros2_input rdogm_ros2_input rdogm_convert rdogm_objects rdogm_dogm_core
                 rdogm_msgs)
rdogm_add_fuzzer(fuzz_radar_scan rdogm_convert rdogm_objects rdogm_dogm_core rdogm_msgs)
rdogm_add_fuzzer(fuzz_radar_pcd rdogm_dataset)
set(RDOGM_FUZZ_TARGETS fuzz_radarscenes_json fuzz_radarscenes_hdf5 fuzz_ros2_input fuzz_radar_scan
                       fuzz_radar_pcd)

# Seed writer for make_corpus.sh (a plain program, no libFuzzer main).
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE rdogm_dataset rdogm_convert rdogm_msgs)
target_compile_options(fuzz_make_seeds PRIVATE ${RDOGM_WARNINGS})
set_target_properties(fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

add_custom_target(fuzz DEPENDS ${RDOGM_FUZZ_TARGETS} fuzz_make_seeds)
