# Node tests: configuration, the tick function on real backends, real-time helpers.
add_executable(openral_node_tests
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
target_link_libraries(openral_node_tests PRIVATE openral::hal_node GTest::gtest_main openral::warnings)
target_compile_definitions(openral_node_tests PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(openral_node_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp/support)
# One lock for every node test: they create DDS participants on domains hashed from the test's
# name (two may share one) and set /dev/cpu_dma_latency, so `ctest -j` runs them one at a time.
gtest_discover_tests(openral_node_tests PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" RESOURCE_LOCK openral_node
  DISCOVERY_TIMEOUT 30)
add_dependencies(openral_test_programs openral_node_tests)

# Its own binary: it replaces malloc/operator new to count heap allocations in the tick.
add_executable(openral_tick_alloc_test test_tick_allocations.cpp)
target_link_libraries(openral_tick_alloc_test PRIVATE openral::hal_node GTest::gtest_main openral::warnings)
target_compile_definitions(openral_tick_alloc_test PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(openral_tick_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp/support)
gtest_discover_tests(openral_tick_alloc_test PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" RESOURCE_LOCK openral_node
  DISCOVERY_TIMEOUT 30)
add_dependencies(openral_test_programs openral_tick_alloc_test)

# Its own binary: it runs the node executable under tests/cpp/tools/live_heap.c (LD_PRELOAD) and
# is its policy, to check that the node's live heap does not grow with traffic.
add_executable(openral_live_heap_test test_live_heap.cpp)
target_link_libraries(openral_live_heap_test PRIVATE openral::hal_core GTest::gtest_main openral::warnings)
target_compile_definitions(openral_live_heap_test PRIVATE
  OPENRAL_NODE_EXE="$<TARGET_FILE:panda_mobile_hal>" OPENRAL_LIVE_HEAP_SO="$<TARGET_FILE:openral_live_heap>")
target_include_directories(openral_live_heap_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp/support
  ${PROJECT_SOURCE_DIR}/tests/cpp/tools)
add_dependencies(openral_live_heap_test panda_mobile_hal openral_live_heap)
gtest_discover_tests(openral_live_heap_test PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" RESOURCE_LOCK openral_node
  DISCOVERY_TIMEOUT 30)
add_dependencies(openral_test_programs openral_live_heap_test)
