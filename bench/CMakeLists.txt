# Benchmarks (built with the project; not run by ctest).
#   cmake --build <build> --target bench_backend_step && <build>/bench/bench_backend_step
add_executable(bench_backend_step bench_backend_step.cpp)
target_link_libraries(bench_backend_step PRIVATE openral::sim mujoco::mujoco openral::warnings)
target_compile_definitions(bench_backend_step PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# C++ policy-side client for the end-to-end latency figure (bench/run_all.sh).
add_executable(e2e_client e2e_client.cpp)
target_link_libraries(e2e_client PRIVATE openral::hal_core openral::warnings)

# LD_PRELOAD heap-call counter (allocations per tick of the whole node process).
add_library(openral_alloc_counter MODULE alloc_counter.c)
set_target_properties(openral_alloc_counter PROPERTIES PREFIX "" OUTPUT_NAME alloc_counter)
# Joint envelope: velocity / position excursions, OSC step response, scripted pick.
#   cmake --build <build> --target bench_safety_envelope && <build>/bench/bench_safety_envelope
add_executable(bench_safety_envelope bench_safety_envelope.cpp)
target_link_libraries(bench_safety_envelope PRIVATE openral::sim mujoco::mujoco openral::warnings)  # free_space.hpp: FK
target_compile_definitions(bench_safety_envelope PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
#   cmake --build <build> --target bench_writer_check && <build>/bench/bench_writer_check [writers]
add_executable(bench_writer_check bench_writer_check.cpp)
target_link_libraries(bench_writer_check PRIVATE openral::hal_core openral::warnings)
# One joint_states dds_write, timed alone (what the e2e "dds_write" part is).
#   cmake --build <build> --target bench_dds_write && <build>/bench/bench_dds_write DOMAIN [HZ] [N]
add_executable(bench_dds_write bench_dds_write.cpp)
target_link_libraries(bench_dds_write PRIVATE openral::hal_core openral::warnings)
# Per-frame cost of the camera renderer for each visual quality and size (headless GL).
#   cmake --build <build> --target bench_camera_render && <build>/bench/bench_camera_render [frames]
add_executable(bench_camera_render bench_camera_render.cpp)
target_link_libraries(bench_camera_render PRIVATE openral::sim mujoco::mujoco openral::warnings)
target_compile_definitions(bench_camera_render PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
