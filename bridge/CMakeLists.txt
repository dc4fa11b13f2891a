# Sensor bridge side: the simulator (dogm_sim) and the DDS bridge node (dogm_bridge).
foreach(dir sim node)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST RDOGM_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
