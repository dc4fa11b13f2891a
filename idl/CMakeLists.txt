# Generates Fast DDS type support from the IDL tree at build time (never committed).
# fastddsgen 2.3 pitfalls handled here (see docs/dds.md): absolute input paths, an existing output
# folder, one scratch folder per IDL file (it regenerates every included IDL next to its output, so
# parallel runs into one folder race) with its own temporary folder (-t; by default every run
# preprocesses into /tmp/<basename>.idl.cc, so radar_msgs/RadarScan.idl and rdogm_msgs/RadarScan.idl
# generated at the same time, or two build trees, read each other's), and the <pkg>/msg/ tree
# mirrored in the output so the generated `#include "std_msgs/msg/Header.h"` lines resolve. Each
# generated PubSubTypes.cxx is then patched so that a malformed sample cannot throw out of
# DataReader::take (patch_type_support.cmake, docs/reliability.md "Fuzzing").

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
foreach(rel ${RDOGM_IDL_FILES})
  get_filename_component(type ${rel} NAME_WE)
  get_filename_component(msgdir ${rel} DIRECTORY)          # <pkg>/msg
  string(REPLACE "/" "_" tag ${rel})
  set(scratch ${SCRATCH_ROOT}/${tag})
  set(outdir ${GEN_ROOT}/${msgdir})
  set(outs ${outdir}/${type}.h ${outdir}/${type}.cxx
           ${outdir}/${type}PubSubTypes.h ${outdir}/${type}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E remove_directory ${scratch}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch} ${scratch}/tmp ${outdir}
    COMMAND ${FASTDDSGEN_EXECUTABLE} -typeros2 -cs -replace -I ${CMAKE_CURRENT_SOURCE_DIR}
            -t ${scratch}/tmp -d ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/${rel} > ${scratch}.log 2>&1
    COMMAND ${CMAKE_COMMAND} -E copy ${scratch}/${type}.h ${scratch}/${type}.cxx
            ${scratch}/${type}PubSubTypes.h ${scratch}/${type}PubSubTypes.cxx ${outdir}/
    COMMAND ${CMAKE_COMMAND} -DFILE=${outdir}/${type}PubSubTypes.cxx -DTYPE=${type}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/patch_type_support.cmake
    DEPENDS ${ALL_IDL_ABS} ${CMAKE_CURRENT_SOURCE_DIR}/patch_type_support.cmake
    COMMENT "fastddsgen ${rel}"
    VERBATIM)
  list(APPEND GEN_SOURCES ${outdir}/${type}.cxx ${outdir}/${type}PubSubTypes.cxx)
  list(APPEND GEN_HEADERS ${outdir}/${type}.h ${outdir}/${type}PubSubTypes.h)
endforeach()

# All message types (ROS 2 standard ones and the project's own) in one library.
add_library(rdogm_msgs ${GEN_SOURCES} ${GEN_HEADERS})
target_include_directories(rdogm_msgs SYSTEM PUBLIC ${GEN_ROOT})
target_link_libraries(rdogm_msgs PUBLIC fastcdr fastrtps)
target_compile_options(rdogm_msgs PRIVATE -w)
set_target_properties(rdogm_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
