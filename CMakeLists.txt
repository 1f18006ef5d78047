cmake_minimum_required(VERSION 3.22)
project(openral_hal_panda_mobile VERSION 0.1.0 LANGUAGES C CXX)

option(OPENRAL_STRICT "Treat warnings as errors" OFF)
# ON: AddressSanitizer + UndefinedBehaviorSanitizer; "thread": ThreadSanitizer (the node's threads).
set(OPENRAL_SANITIZE OFF CACHE STRING "OFF | ON (ASan + UBSan) | thread (TSan)")
option(OPENRAL_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; ASan + UBSan)" OFF)
option(OPENRAL_BUILD_PYTHON "Build the openral_hal pybind11 module and Python IDL types" ON)
# The openral_client wheel (client/pyproject.toml, scikit-build-core sets it): installs the module,
# the private libddsc, the generated Python modules and the client's data (bindings/wheel.cmake).
option(OPENRAL_WHEEL "Install the contents of the openral_client wheel (component openral_wheel)" OFF)
option(BUILD_TESTING "Build the GoogleTest unit tests" ON)
option(OPENRAL_BUILD_BENCH "Build the benchmark executables in bench/ (no test needs them)" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ccache, when installed (scripts/setup.sh installs it): its cache lives outside the clone, so a
# fresh clone or a second build dir with the same flags compiles only what changed.
# CCACHE_BASEDIR: paths inside the checkout reach the compiler relative to the build dir, so two
# build dirs of one checkout (build/, build-deb/ in CI) share objects when their flags are the
# same, and so do two checkouts for trees without -g (with -g the working directory is hashed).
find_program(OPENRAL_CCACHE ccache)
if(OPENRAL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  # pch_defines, time_macros: without them ccache never caches a file built with a precompiled header.
  set(_openral_ccache ${CMAKE_COMMAND} -E env CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
    CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${OPENRAL_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${_openral_ccache})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${_openral_ccache})
endif()
# Precompiled headers for the heavy libraries (Eigen, pybind11, spdlog); OFF to check that
# every file includes what it uses.
option(OPENRAL_PCH "Precompile the heavy third-party headers" ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# The DDS library (docs/design.md, "The DDS library"). bundled: the project's own Cyclone DDS
# 0.10.5 with the patches in third_party/cyclonedds/, built by scripts/build_cyclonedds.sh at
# configure time when its cached prefix is missing. system: a Cyclone 0.10.x found by
# find_package (e.g. a ROS 2 install's); the node then warns at start about the fixes it lacks.
set(OPENRAL_CYCLONEDDS bundled CACHE STRING "bundled | system")
set_property(CACHE OPENRAL_CYCLONEDDS PROPERTY STRINGS bundled system)
if(OPENRAL_CYCLONEDDS STREQUAL "bundled")
  file(GLOB _openral_cdds_patches ${CMAKE_CURRENT_SOURCE_DIR}/third_party/cyclonedds/patches/*.patch)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build_cyclonedds.sh ${_openral_cdds_patches})
  execute_process(COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/build_cyclonedds.sh
    OUTPUT_VARIABLE OPENRAL_CYCLONEDDS_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _openral_cdds_rc)
  if(NOT _openral_cdds_rc EQUAL 0)
    message(FATAL_ERROR "OPENRAL_CYCLONEDDS=bundled: scripts/build_cyclonedds.sh failed (see above); "
      "or configure with -DOPENRAL_CYCLONEDDS=system to use an installed Cyclone DDS 0.10")
  endif()
  # A changed patch is a new prefix: forget the one an earlier configure cached.
  string(FIND "${CycloneDDS_DIR}" "${OPENRAL_CYCLONEDDS_PREFIX}/" _openral_cdds_at)
  if(CycloneDDS_DIR AND NOT _openral_cdds_at EQUAL 0)
    unset(CycloneDDS_DIR CACHE)
  endif()
  find_package(CycloneDDS 0.10.5 EXACT REQUIRED PATHS ${OPENRAL_CYCLONEDDS_PREFIX} NO_DEFAULT_PATH)
  foreach(_p IN LISTS _openral_cdds_patches)
    get_filename_component(_n ${_p} NAME_WE)
    list(APPEND OPENRAL_CYCLONEDDS_PATCHES ${_n})
  endforeach()
  # The bundled idlc comes first for find_program (idl/: the Python IDL types).
  list(PREPEND CMAKE_PROGRAM_PATH ${OPENRAL_CYCLONEDDS_PREFIX}/bin)
elseif(OPENRAL_CYCLONEDDS STREQUAL "system")
  find_package(CycloneDDS 0.10 REQUIRED)
  set(OPENRAL_CYCLONEDDS_PATCHES "")
else()
  message(FATAL_ERROR "OPENRAL_CYCLONEDDS is '${OPENRAL_CYCLONEDDS}': expected bundled or system")
endif()
message(STATUS "Cyclone DDS ${CycloneDDS_VERSION} (${OPENRAL_CYCLONEDDS}) from ${CycloneDDS_DIR}")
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

if(OPENRAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OPENRAL_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(OPENRAL_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(OPENRAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(BUILD_TESTING)
  enable_testing()  # before the subdirectories, so tests they add reach ctest
  # Every program ctest runs; each directory that adds a test adds its program here. The
  # sanitizer tree of CI builds this (and the fuzzers) instead of everything.
  add_custom_target(openral_test_programs)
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
if(OPENRAL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
include(packaging/openral_package.cmake)
