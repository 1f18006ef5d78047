# Benchmarks (built with the project; not run by ctest).
#   cmake --build <build> --target bench_backend_step && <build>/bench/bench_backend_step
add_executable(bench_backend_step bench_backend_step.cpp)
target_link_libraries(bench_backend_step PRIVATE openral::sim mujoco::mujoco openral::warnings)
target_compile_definitions(bench_backend_step PRIVATE OPENRAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

#   cmake --build <build> --target bench_writer_check && <build>/bench/bench_writer_check [writers]
add_executable(bench_writer_check bench_writer_check.cpp)
target_link_libraries(bench_writer_check PRIVATE openral::hal_core openral::warnings)
