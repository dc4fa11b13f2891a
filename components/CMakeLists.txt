# Each component is a pure core library plus, where it talks DDS, a thin node.
add_subdirectory(common)
add_subdirectory(dds)
add_subdirectory(convert)
foreach(dir cluster dataset render dogm dogm/objects dogm/pipeline dogm/node eval static_map_exporter
    recorder)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST RDOGM_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
