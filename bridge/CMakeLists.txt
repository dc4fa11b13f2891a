# Sensor bridge side: RadarScenes-layout I/O (pure), the simulator, and the DDS bridge node.
foreach(dir radarscenes sim node)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND NOT dir IN_LIST RDOGM_SKIP_DIRS)
    add_subdirectory(${dir})
  endif()
endforeach()
