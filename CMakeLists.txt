cmake_minimum_required(VERSION 3.22)
project(rdogm VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RDOGM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RDOGM_BUILD_BENCH "Build dogm_bench (Google Benchmark)" ON)
set(RDOGM_SKIP_DIRS "" CACHE STRING "Developer aid: sub-folders to leave out of the build (e.g. \"eval;sim\")")
option(RDOGM_CYCLONE_TESTS "Build the cross-vendor tests against Cyclone DDS" ON)
option(RDOGM_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer (docs/reliability.md)" OFF)
if(RDOGM_SANITIZE)
  # float-cast-overflow: part of clang's "undefined", not of GCC's (a double too large for an int
  # cell index, found by tests/fuzz); no recovery, so every report fails its test.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 with -fsanitize reports std::function inside <regex> as maybe-uninitialized (a false
    # positive in libstdc++ that the plain build does not show).
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
option(RDOGM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; instruments everything, docs/reliability.md)" OFF)
if(RDOGM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RDOGM_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# ccache (scripts/bootstrap.sh installs it) makes a repeated build of unchanged sources on one
# machine a cache lookup; off with -DRDOGM_CCACHE=OFF.
option(RDOGM_CCACHE "Compile through ccache when it is installed" ON)
find_program(RDOGM_CCACHE_PROGRAM ccache)
if(RDOGM_CCACHE AND RDOGM_CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${RDOGM_CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RDOGM_CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Warnings for the project's own code (generated code gets its own, quieter flags).
set(RDOGM_WARNINGS -Wall -Wextra -Wpedantic)

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(PNG REQUIRED)
find_package(nanoflann QUIET)

if(RDOGM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# Where the repository's own config files live (tests and tools read defaults from here).
set(RDOGM_CONFIG_DIR ${CMAKE_SOURCE_DIR}/config)
set(RDOGM_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared)

add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(bridge)
if(RDOGM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RDOGM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(RDOGM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
