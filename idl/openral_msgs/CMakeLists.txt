# openral_msgs as a ROS 2 interface package, built by colcon in a ROS 2 workspace from the same
# .msg files the HAL's own build hashes (idl/cmake/rihs01.py). Not part of the root CMake project,
# which generates the DDS types from the .idl files beside them.
cmake_minimum_required(VERSION 3.16)
project(openral_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

file(GLOB _openral_msgs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${_openral_msgs} DEPENDENCIES builtin_interfaces std_msgs)

# The PyPI ROS 2 wheels export their `<pkg>__rosidl_generator_py` targets with the include
# directories of the machine that built the wheels (/opt/python/...), and CMake refuses a target
# that includes a non-existent path. Point them at this interpreter's headers and numpy's.
find_package(Python3 QUIET COMPONENTS Interpreter Development.Module NumPy)
foreach(_dep builtin_interfaces std_msgs)
  set(_t ${_dep}::${_dep}__rosidl_generator_py)
  if(TARGET ${_t} AND Python3_FOUND)
    get_target_property(_inc ${_t} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc MATCHES "/opt/python/")
      set_target_properties(${_t} PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
    endif()
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
