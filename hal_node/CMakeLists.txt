# Core: typed commands, robot description, decoder, packer, accumulator, tick timing.
add_library(openral_hal_core
  src/commands.cpp
  src/robot_description.cpp
  src/packer.cpp
)
target_include_directories(openral_hal_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(openral_hal_core
  PUBLIC openral::msgs
  PRIVATE yaml-cpp openral::warnings)
add_library(openral::hal_core ALIAS openral_hal_core)
