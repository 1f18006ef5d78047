# Simulation backend tests (real MuJoCo 2.2 + the digital twin). ctest -R '^sim\.'
set(OPENRAL_SIM_TEST_SOURCES
  test_base_servo.cpp
  test_digital_twin.cpp
  test_episode_reset.cpp
  test_gripper_servo.cpp
  test_joint_envelope.cpp
  test_joint_position.cpp
  test_mujoco_backend.cpp
  test_osc_controller.cpp
  test_ros_mujoco_state.cpp
  test_scripted_pick.cpp
  test_substep_plan.cpp)
add_executable(openral_sim_tests ${OPENRAL_SIM_TEST_SOURCES})
target_link_libraries(openral_sim_tests PRIVATE openral::sim mujoco::mujoco GTest::gtest_main openral::warnings)
target_compile_definitions(openral_sim_tests PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# random_commands.hpp; the backend's own headers for its plain parts (substep_plan.hpp)
target_include_directories(openral_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench ${PROJECT_SOURCE_DIR}/sim_backend/src)
gtest_discover_tests(openral_sim_tests TEST_PREFIX "sim."
  PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" DISCOVERY_TIMEOUT 30)

# Allocation counting replaces the process allocator, so it gets its own binary.
add_executable(openral_sim_alloc_tests test_step_allocations.cpp)
target_link_libraries(openral_sim_alloc_tests PRIVATE openral::sim mujoco::mujoco GTest::gtest_main openral::warnings)
target_compile_definitions(openral_sim_alloc_tests PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(openral_sim_alloc_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp/support)
gtest_discover_tests(openral_sim_alloc_tests TEST_PREFIX "sim."
  PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV}" DISCOVERY_TIMEOUT 30)

# The offscreen renderer needs headless GL (Mesa's EGL or OSMesa), so it has its own binary:
# Mesa's dlopen'ed driver leaks two small blocks at exit that no LSan suppression can name.
add_executable(openral_render_tests test_scene_renderer.cpp)
target_link_libraries(openral_render_tests PRIVATE openral::sim mujoco::mujoco GTest::gtest_main openral::warnings)
target_compile_definitions(openral_render_tests PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(openral_render_tests TEST_PREFIX "sim."
  PROPERTIES ENVIRONMENT "${OPENRAL_TEST_ENV};ASAN_OPTIONS=detect_leaks=0" DISCOVERY_TIMEOUT 30)
add_dependencies(openral_test_programs openral_sim_tests openral_sim_alloc_tests openral_render_tests)
