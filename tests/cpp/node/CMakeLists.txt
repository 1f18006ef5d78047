# Node tests: configuration, the tick function on real backends, real-time helpers.
# A node test binary `name` from `sources`, linked to `libs` (default openral::hal_node), with the
# test support headers. One lock for every node test: they create DDS participants on domains
# hashed from the test's name (two may share one) and set /dev/cpu_dma_latency, so `ctest -j`
# runs them one at a time.
function(openral_node_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LIBS)
    set(T_LIBS openral::hal_node)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main openral::warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp/support)
  gtest_discover_tests(${name} PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" RESOURCE_LOCK openral_node
    DISCOVERY_TIMEOUT 30)
  add_dependencies(openral_test_programs ${name})
endfunction()

openral_node_test(openral_node_tests SOURCES
  test_camera_feed.cpp
  test_node_config.cpp
  test_tick_loop.cpp
  test_tick_reset.cpp
  test_lockstep_loop.cpp
  test_tick_sources.cpp
  test_realtime.cpp
  test_malloc_policy.cpp
  test_participant_security.cpp
  test_command_reader.cpp
  test_dds_library.cpp
  test_hal_node.cpp)
target_compile_definitions(openral_node_tests PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Its own binary: it replaces malloc/operator new to count heap allocations in the tick.
openral_node_test(openral_tick_alloc_test SOURCES test_tick_allocations.cpp)
target_compile_definitions(openral_tick_alloc_test PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Its own binary: it runs the node executable under tests/cpp/tools/live_heap.c (LD_PRELOAD) and
# is its policy, to check that the node's live heap does not grow with traffic.
openral_node_test(openral_live_heap_test SOURCES test_live_heap.cpp LIBS openral::hal_core)
target_compile_definitions(openral_live_heap_test PRIVATE
  OPENRAL_NODE_EXE="$<TARGET_FILE:panda_mobile_hal>" OPENRAL_LIVE_HEAP_SO="$<TARGET_FILE:openral_live_heap>")
target_include_directories(openral_live_heap_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp/tools)
add_dependencies(openral_live_heap_test panda_mobile_hal openral_live_heap)
