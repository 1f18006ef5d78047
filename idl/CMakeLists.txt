# Every wire type, generated to C by idlc (and to Python for the tests when requested).
file(GLOB_RECURSE OPENRAL_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/msg/*.idl)
list(SORT OPENRAL_IDL_FILES)

idlc_generate(TARGET openral_msgs_idl
  FILES ${OPENRAL_IDL_FILES}
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  WARNINGS no-implicit-extensibility)

# Compiled once into one static library (idlc_generate's target would recompile them in every
# consumer).
add_library(openral_msgs STATIC)
target_link_libraries(openral_msgs PRIVATE openral_msgs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(openral_msgs PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
add_library(openral::msgs ALIAS openral_msgs)

set(OPENRAL_IDL_FILES ${OPENRAL_IDL_FILES} PARENT_SCOPE)
