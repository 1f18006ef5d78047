cmake_minimum_required(VERSION 3.22)
project(openral_hal_panda_mobile VERSION 0.1.0 LANGUAGES C CXX)

option(OPENRAL_STRICT "Treat warnings as errors" OFF)
# ON: AddressSanitizer + UndefinedBehaviorSanitizer; "thread": ThreadSanitizer (the node's threads).
set(OPENRAL_SANITIZE OFF CACHE STRING "OFF | ON (ASan + UBSan) | thread (TSan)")
option(OPENRAL_BUILD_PYTHON "Build the openral_hal pybind11 module and Python IDL types" ON)
option(BUILD_TESTING "Build the GoogleTest unit tests" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

find_package(CycloneDDS 0.10 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SROS2 keystore checks

# Warnings for our own targets only (generated IDL code is compiled without them).
add_library(openral_warnings INTERFACE)
target_compile_options(openral_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${OPENRAL_STRICT}>:-Werror>)
add_library(openral::warnings ALIAS openral_warnings)

if(OPENRAL_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(OPENRAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(BUILD_TESTING)
  enable_testing()  # before the subdirectories, so tests they add reach ctest
endif()

add_subdirectory(idl)
add_subdirectory(hal_node)
add_subdirectory(sim_backend)
if(OPENRAL_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
