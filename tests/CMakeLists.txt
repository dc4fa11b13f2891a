# Tests mirror the source tree. Every DDS test gets its own domain id (see tests/dds).

# rdogm_add_gtest(NAME SOURCES a.cpp b.cpp LIBS lib1 lib2 [ENV K=V ...] [TIMEOUT s] [LABELS l])
# One GoogleTest binary registered as one ctest test (keeps `ctest -N` readable and lets a DDS
# test binary own exactly one domain id).
function(rdogm_add_gtest name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;ENV;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_options(${name} PRIVATE ${RDOGM_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}"
    RDOGM_SHARED_DIR="${RDOGM_SHARED_DIR}"
    RDOGM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    RDOGM_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT})
  if(T_ENV)
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "${T_ENV}")
  endif()
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
    # DDS tests stream multi-MB samples with deadlines: never beside another test on 2 cores.
    if("dds" IN_LIST T_LABELS OR "integration" IN_LIST T_LABELS)
      set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
    endif()
  endif()
endfunction()

foreach(dir common dds convert cluster dataset dogm objects render bridge eval static_map_exporter recorder integration ros2 reliability
    security)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST RDOGM_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
