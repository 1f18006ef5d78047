# Core: typed commands, robot description, decoder, packer, accumulator, tick timing.
# Every src/*.cpp is core library code; the node's DDS/threads code lives in src/node/.
file(GLOB OPENRAL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(openral_hal_core ${OPENRAL_CORE_SOURCES})
target_include_directories(openral_hal_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(openral_hal_core
  PUBLIC openral::msgs
  PRIVATE yaml-cpp OpenSSL::Crypto openral::warnings)
add_library(openral::hal_core ALIAS openral_hal_core)
# The seeded episode draw rounds the same on every platform only without fused multiply-adds.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/episode.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)

# The node: DDS graph, command reader, tick loop, state publisher, real-time helpers.
file(GLOB OPENRAL_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/node/*.cpp)
add_library(openral_hal_node ${OPENRAL_NODE_SOURCES})
# CMAKE_DL_LIBS: dladdr finds libddsc's directory, where its DDS Security plugins are.
target_link_libraries(openral_hal_node
  PUBLIC openral::hal_core openral::sim Threads::Threads
  PRIVATE yaml-cpp spdlog::spdlog ${CMAKE_DL_LIBS} openral::warnings)
string(JOIN "," _openral_cdds_patch_list ${OPENRAL_CYCLONEDDS_PATCHES})
target_compile_definitions(openral_hal_node PRIVATE
  OPENRAL_CYCLONEDDS_PATCHES="${_openral_cdds_patch_list}" OPENRAL_VERSION="${PROJECT_VERSION}")
# The git revision for --version, refreshed on every build (a header rewritten only on change).
set(_openral_rev_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(openral_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${_openral_rev_dir}/openral_git_revision.hpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${_openral_rev_dir}/openral_git_revision.hpp
  COMMENT "git revision for --version" VERBATIM)
add_dependencies(openral_hal_node openral_git_revision)
target_include_directories(openral_hal_node PRIVATE ${_openral_rev_dir})
add_library(openral::hal_node ALIAS openral_hal_node)
if(OPENRAL_PCH)
  target_precompile_headers(openral_hal_node PRIVATE <spdlog/spdlog.h>)
endif()

add_executable(panda_mobile_hal app/main.cpp app/default_paths.cpp)
target_link_libraries(panda_mobile_hal PRIVATE openral::hal_node CLI11::CLI11 spdlog::spdlog openral::warnings)
# OPENRAL_INSTALL_LAYOUT (the Debian package, packaging/): the default configs are the installed
# conffiles under /etc/openral, and libddsc is found in the package's private library directory.
option(OPENRAL_INSTALL_LAYOUT "Build for the installed layout: /etc/openral configs, private libddsc (packaging/)" OFF)
set(OPENRAL_PACKAGE_SYSCONFDIR /etc/openral CACHE INTERNAL "installed config directory")
set(OPENRAL_PACKAGE_LIBDIR lib/openral-panda-mobile-hal CACHE INTERNAL "private library dir, relative to the prefix")
if(OPENRAL_INSTALL_LAYOUT)
  set(_openral_node_config ${OPENRAL_PACKAGE_SYSCONFDIR}/panda_mobile/node.yaml)
  set(_openral_loopback_config ${OPENRAL_PACKAGE_SYSCONFDIR}/cyclonedds-loopback.xml)
  set(_openral_robosuite_scene ${CMAKE_INSTALL_PREFIX}/share/openral-panda-mobile-hal/robosuite-look/panda_mobile_look.xml)
  set_target_properties(panda_mobile_hal PROPERTIES
    INSTALL_RPATH ${CMAKE_INSTALL_PREFIX}/${OPENRAL_PACKAGE_LIBDIR})
else()
  set(_openral_node_config ${PROJECT_SOURCE_DIR}/config/panda_mobile/node.yaml)
  set(_openral_loopback_config ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml)
  # scripts/fetch_robosuite_assets.sh's scene (setup.sh runs it).
  set(_openral_robosuite_scene ${PROJECT_SOURCE_DIR}/.deps/robosuite-look/panda_mobile_look.xml)
endif()
# Only default_paths.cpp sees the layout, so main.cpp's object is the same in both layouts (and
# ccache gives the package build the one of the source-tree build).
set_source_files_properties(app/default_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "OPENRAL_DEFAULT_NODE_CONFIG=\"${_openral_node_config}\";OPENRAL_LOOPBACK_CYCLONE_CONFIG=\"${_openral_loopback_config}\";OPENRAL_ROBOSUITE_SCENE=\"${_openral_robosuite_scene}\"")
install(TARGETS panda_mobile_hal RUNTIME DESTINATION bin)
