find_package(GTest REQUIRED)
include(GoogleTest)

# Tests run with the loopback-only Cyclone config, whatever the caller's environment says.
set(OPENRAL_TEST_ENV "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml"
  "OPENRAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# Core (HAL logic) unit tests: one file per concept, tests/cpp/core/test_<concept>.cpp.
file(GLOB OPENRAL_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/core/*.cpp)
if(OPENRAL_CORE_TESTS)
  add_executable(openral_core_tests ${OPENRAL_CORE_TESTS})
  target_link_libraries(openral_core_tests PRIVATE openral::hal_core GTest::gtest_main openral::warnings)
  target_compile_definitions(openral_core_tests PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(openral_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp/support)
  add_dependencies(openral_test_programs openral_core_tests)
  gtest_discover_tests(openral_core_tests PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" DISCOVERY_TIMEOUT 30)
endif()

# Simulation backend tests (MuJoCo, digital twin) are defined next to their sources' owner.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/sim/CMakeLists.txt)
  add_subdirectory(cpp/sim)
endif()
# Node (DDS, tick loop) tests.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/node/CMakeLists.txt)
  add_subdirectory(cpp/node)
endif()
# Helper programs for the Python over-the-wire tests (tests/python).
add_subdirectory(cpp/tools)
# panda_mobile_render's CSV reader (sim_backend/tools/state_csv.cpp).
add_executable(openral_render_tool_tests cpp/tools/test_state_csv.cpp
  ${PROJECT_SOURCE_DIR}/sim_backend/tools/state_csv.cpp)
target_include_directories(openral_render_tool_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim_backend/tools)
target_link_libraries(openral_render_tool_tests PRIVATE GTest::gtest_main openral::msgs openral::warnings)
add_dependencies(openral_test_programs openral_render_tool_tests)
gtest_discover_tests(openral_render_tool_tests TEST_PREFIX "tools."
  PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" DISCOVERY_TIMEOUT 30)
