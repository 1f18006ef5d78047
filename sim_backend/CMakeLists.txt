# openral_sim: the Backend interface, the MuJoCo 2.2 backend (OSC, joint PD, gripper, base
# servos), the digital twin, and the offscreen renderer (headless GL, SceneRenderer). MuJoCo and Eigen are PRIVATE: public headers pull in neither.
add_library(openral_sim
  src/arm_dynamics.cpp
  src/base_servo.cpp
  src/digital_twin.cpp
  src/joint_envelope.cpp
  src/joint_limiter.cpp
  src/joint_pd_controller.cpp
  src/model_map.cpp
  src/mujoco_backend.cpp
  src/mujoco_handles.cpp
  src/offscreen_gl.cpp
  src/osc_controller.cpp
  src/scene_renderer.cpp
  src/scripted_pick.cpp
  src/substep_plan.cpp)
target_include_directories(openral_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(openral_sim
  PUBLIC openral::hal_core
  PRIVATE mujoco::mujoco Eigen3::Eigen ${CMAKE_DL_LIBS} openral::warnings)
add_library(openral::sim ALIAS openral_sim)
if(OPENRAL_PCH)
  target_precompile_headers(openral_sim PRIVATE <Eigen/Core> <Eigen/Cholesky> <Eigen/Geometry>)
endif()

# Absolute path of the shipped MJCF, for tests / benches that need it without a description.
set(OPENRAL_SIM_MODEL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models CACHE INTERNAL "panda_mobile MJCF dir")

# Step-time benchmark (bench/bench_backend_step.cpp).
if(OPENRAL_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench ${CMAKE_BINARY_DIR}/bench)
endif()
add_subdirectory(tools)
