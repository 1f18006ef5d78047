add_library(openral_sim INTERFACE)
target_include_directories(openral_sim INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(openral_sim INTERFACE openral::hal_core)
add_library(openral::sim ALIAS openral_sim)
