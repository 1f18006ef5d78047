# Benchmarks (built with the project; not run by ctest).
#   cmake --build <build> --target bench_backend_step && <build>/bench/bench_backend_step
add_executable(bench_backend_step bench_backend_step.cpp)
target_link_libraries(bench_backend_step PRIVATE openral::sim mujoco::mujoco openral::warnings)
target_compile_definitions(bench_backend_step PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Joint envelope (issue 9): velocity / position excursions, OSC step response, scripted pick.
#   cmake --build <build> --target bench_safety_envelope && <build>/bench/bench_safety_envelope
add_executable(bench_safety_envelope bench_safety_envelope.cpp)
target_link_libraries(bench_safety_envelope PRIVATE openral::sim openral::warnings)
target_compile_definitions(bench_safety_envelope PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
