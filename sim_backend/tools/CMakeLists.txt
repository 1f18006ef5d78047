# panda_mobile_render: headless PNG frames of the MuJoCo scene from a CSV of joint states
# (used by the pick demo for the grasp / lift frames). The GL context and the renderer are
# openral_sim's (offscreen_gl, scene_renderer): EGL and OSMesa are opened at run time.
find_package(PNG REQUIRED)

add_executable(panda_mobile_render render_frames.cpp state_csv.cpp png_writer.cpp)
target_link_libraries(panda_mobile_render PRIVATE openral::sim mujoco::mujoco PNG::PNG CLI11::CLI11
  openral::warnings)

# Smoke test: render the two frames of testdata/smoke_states.csv headless and let the tool's
# --check assert that each PNG is not one flat colour (render_smoke.cmake also checks the files).
if(BUILD_TESTING)
  add_dependencies(openral_test_programs panda_mobile_render)
  add_test(NAME render_frames_smoke
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:panda_mobile_render>
      -DMODEL=${OPENRAL_SIM_MODEL_DIR}/panda_mobile.xml
      -DSTATES=${CMAKE_CURRENT_SOURCE_DIR}/testdata/smoke_states.csv
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/render_smoke -P ${CMAKE_CURRENT_SOURCE_DIR}/render_smoke.cmake)
  set_tests_properties(render_frames_smoke PROPERTIES TIMEOUT 120
    # Mesa's dlopen'ed GL driver leaks two small blocks at exit (unknown module, so no LSan
    # suppression can name it); leak checking stays on for every other test.
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
