# Generates Fast DDS type support from the IDL tree at build time (never committed).
# fastddsgen 2.3 pitfalls handled here (see docs/dds.md): absolute input paths, an existing output
# folder, one run per package with a scratch folder of its own (it regenerates every included IDL
# next to its output, so parallel runs into one folder race) and its own temporary folder (-t; by
# default every run preprocesses into /tmp/<basename>.idl.cc, so radar_msgs/RadarScan.idl and
# rdogm_msgs/RadarScan.idl generated at the same time, or two build trees, read each other's),
# and the <pkg>/msg/ tree mirrored in the output so the generated
# `#include "std_msgs/msg/Header.h"` lines resolve. Each generated PubSubTypes.cxx is then patched
# so that a malformed sample cannot throw out of DataReader::take (patch_type_support.cmake,
# docs/reliability.md "Fuzzing").

find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

file(GLOB RDOGM_IDL_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/msg/*.idl)
list(SORT RDOGM_IDL_FILES)

set(GEN_ROOT ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(SCRATCH_ROOT ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set(ALL_IDL_ABS "")
foreach(rel ${RDOGM_IDL_FILES})
  list(APPEND ALL_IDL_ABS ${CMAKE_CURRENT_SOURCE_DIR}/${rel})
endforeach()

set(GEN_SOURCES "")
set(GEN_HEADERS "")
# One fastddsgen run (one JVM start, about 2.5 s of CPU) per package, not per file.
set(RDOGM_IDL_PACKAGES "")
foreach(rel ${RDOGM_IDL_FILES})
  get_filename_component(msgdir ${rel} DIRECTORY)          # <pkg>/msg
  list(APPEND RDOGM_IDL_PACKAGES ${msgdir})
endforeach()
list(REMOVE_DUPLICATES RDOGM_IDL_PACKAGES)
foreach(msgdir ${RDOGM_IDL_PACKAGES})
  string(REPLACE "/" "_" tag ${msgdir})
  set(scratch ${SCRATCH_ROOT}/${tag})
  set(outdir ${GEN_ROOT}/${msgdir})
  set(inputs "")
  set(outs "")
  set(copies "")
  foreach(rel ${RDOGM_IDL_FILES})
    get_filename_component(dir ${rel} DIRECTORY)
    if(NOT dir STREQUAL msgdir)
      continue()
    endif()
    get_filename_component(type ${rel} NAME_WE)
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${rel})
    list(APPEND outs ${outdir}/${type}.h ${outdir}/${type}.cxx
                     ${outdir}/${type}PubSubTypes.h ${outdir}/${type}PubSubTypes.cxx)
    list(APPEND copies
      COMMAND ${CMAKE_COMMAND} -E copy ${scratch}/${type}.h ${scratch}/${type}.cxx
              ${scratch}/${type}PubSubTypes.h ${scratch}/${type}PubSubTypes.cxx ${outdir}/
      COMMAND ${CMAKE_COMMAND} -DFILE=${outdir}/${type}PubSubTypes.cxx -DTYPE=${type}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/patch_type_support.cmake)
    list(APPEND GEN_SOURCES ${outdir}/${type}.cxx ${outdir}/${type}PubSubTypes.cxx)
    list(APPEND GEN_HEADERS ${outdir}/${type}.h ${outdir}/${type}PubSubTypes.h)
  endforeach()
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${scratch}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch} ${scratch}/tmp ${outdir}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -typeros2 -cs -replace -I ${CMAKE_CURRENT_SOURCE_DIR}
            -t ${scratch}/tmp -d ${scratch} ${inputs} > ${scratch}.log 2>&1
    ${copies}
    DEPENDS ${ALL_IDL_ABS} ${CMAKE_CURRENT_SOURCE_DIR}/patch_type_support.cmake
    COMMENT "fastddsgen ${msgdir}"
    VERBATIM)
endforeach()

# All message types (ROS 2 standard ones and the project's own) in one library.
add_library(rdogm_msgs ${GEN_SOURCES} ${GEN_HEADERS})
target_include_directories(rdogm_msgs SYSTEM PUBLIC ${GEN_ROOT})
target_link_libraries(rdogm_msgs PUBLIC fastcdr fastrtps)
target_compile_options(rdogm_msgs PRIVATE -w)
# One translation unit per batch of generated files: the Fast CDR / Fast DDS headers every
# generated file includes are parsed once per batch, not once per file (most of this library's
# build time). Generated code keeps its types in per-message namespaces, so the batches compile as
# the files do alone.
set_target_properties(rdogm_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON
                      UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
