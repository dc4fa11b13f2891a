# ROS 2 (ament/rosidl) build of this interface package, from the .msg files, which rosidl turns
# into the same IDL as msg/*.idl. Put this folder in a colcon workspace and build it there.
# The project's own CMake build never enters this folder as a subdirectory: it runs fastddsgen on
# msg/*.idl directly (see ../CMakeLists.txt).
cmake_minimum_required(VERSION 3.8)
project(rdogm_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/RadarDetection.msg"
  "msg/RadarScan.msg"
  "msg/DynamicGrid.msg"
  "msg/DynamicObject.msg"
  "msg/DynamicObjectArray.msg"
  DEPENDENCIES std_msgs geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
