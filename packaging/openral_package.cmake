# The Debian package openral-panda-mobile-hal (docs/package.md): CPack's DEB generator,
# built by scripts/build_package.sh. Only with -DOPENRAL_INSTALL_LAYOUT=ON (hal_node/CMakeLists.txt),
# which compiles the node with the /etc/openral default configs and its private-libddsc RPATH;
# without it, `cmake --install` installs the bare executable as before.
#
# Layout (prefix /usr):
#   /usr/bin/panda_mobile_hal                     RUNPATH /usr/lib/openral-panda-mobile-hal
#   /usr/lib/openral-panda-mobile-hal/            the project's Cyclone DDS: libddsc + DDS Security
#                                                 plugins (the node finds them beside libddsc)
#   /etc/openral/                                 conffiles: node.yaml, robot.yaml, loopback
#                                                 Cyclone config, hal.env (the unit's real-time settings)
#   /usr/share/openral-panda-mobile-hal/models/   the MJCF (robot.yaml's model: points here)
#   /usr/lib/systemd/system/openral-hal@.service  template unit, an instance per ROS 2 namespace
#   /usr/lib/systemd/system-generators/openral-hal-generator   hal*.env -> limits drop-ins
#   /usr/lib/sysusers.d/openral-hal.conf          the service's system user
#   /usr/share/man/man1/panda_mobile_hal.1.gz
if(NOT OPENRAL_INSTALL_LAYOUT)
  return()
endif()

set(OPENRAL_PACKAGE_NAME openral-panda-mobile-hal)
set(_pkg_src ${CMAKE_CURRENT_LIST_DIR})
set(_pkg_gen ${CMAKE_BINARY_DIR}/packaging)
set(_etc ${OPENRAL_PACKAGE_SYSCONFDIR})                      # /etc/openral
set(_share share/${OPENRAL_PACKAGE_NAME})
file(MAKE_DIRECTORY ${_pkg_gen})
if(NOT CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  message(FATAL_ERROR "OPENRAL_INSTALL_LAYOUT: CMAKE_INSTALL_PREFIX must be /usr (got ${CMAKE_INSTALL_PREFIX})")
endif()

# --- The project's Cyclone DDS, private -------------------------------------------------------
if(OPENRAL_CYCLONEDDS STREQUAL "bundled")
  file(GLOB _openral_ddsc ${OPENRAL_CYCLONEDDS_PREFIX}/lib/libddsc.so.0*)
  set(_openral_dds_plugins)
  foreach(_p auth ac crypto)
    list(APPEND _openral_dds_plugins ${OPENRAL_CYCLONEDDS_PREFIX}/lib/libdds_security_${_p}.so)
  endforeach()
  # libddsc.so.0 is a symlink: install(FILES) keeps it one.
  install(FILES ${_openral_ddsc} ${_openral_dds_plugins} DESTINATION ${OPENRAL_PACKAGE_LIBDIR})
  # Cyclone's own RUNPATH ($ORIGIN/../lib) names /usr/lib/lib once installed: drop it from
  # libddsc, point the plugins at their own directory (libddsc), and strip like the node.
  install(CODE "set(OPENRAL_PRIVATE_LIBDIR \"${OPENRAL_PACKAGE_LIBDIR}\")
set(OPENRAL_STRIP \"${CMAKE_STRIP}\")")
  install(SCRIPT ${_pkg_src}/fix_private_libs.cmake)
else()
  message(WARNING "OPENRAL_CYCLONEDDS=${OPENRAL_CYCLONEDDS}: the package will depend on the system's "
    "libddsc (dpkg-shlibdeps) instead of shipping the project's patched Cyclone DDS")
endif()

# --- Configs (conffiles) ----------------------------------------------------------------------
# robot.yaml's model: is relative to the source tree; the installed one names the shared MJCF.
set(_robot_yaml ${PROJECT_SOURCE_DIR}/config/panda_mobile/robot.yaml)
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_robot_yaml})
file(READ ${_robot_yaml} _robot)
string(REGEX REPLACE "\nmodel: [^\n]*" "\nmodel: ${CMAKE_INSTALL_PREFIX}/${_share}/models/panda_mobile.xml   # the package's MJCF"
  _robot_installed "${_robot}")
if(_robot_installed STREQUAL _robot)
  message(FATAL_ERROR "packaging: no 'model:' line to rewrite in ${_robot_yaml}")
endif()
file(WRITE ${_pkg_gen}/robot.yaml "${_robot_installed}")

install(FILES ${PROJECT_SOURCE_DIR}/config/panda_mobile/node.yaml ${_pkg_gen}/robot.yaml
  DESTINATION ${_etc}/panda_mobile)
install(FILES ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml ${PROJECT_SOURCE_DIR}/config/cyclonedds-unicast.xml
  ${_pkg_src}/hal.env DESTINATION ${_etc})
set(OPENRAL_PACKAGE_CONFFILES
  ${_etc}/panda_mobile/node.yaml ${_etc}/panda_mobile/robot.yaml
  ${_etc}/cyclonedds-loopback.xml ${_etc}/cyclonedds-unicast.xml ${_etc}/hal.env)

# --- MJCF assets -------------------------------------------------------------------------------
install(DIRECTORY ${OPENRAL_SIM_MODEL_DIR}/ DESTINATION ${_share}/models)

# --- robosuite's look: the cameras' render scene (scripts/fetch_robosuite_assets.sh, MIT) -------
# Its meshes, textures, manifest and robosuite's LICENSE and AUTHORS, where the installed node
# looks for it (hal_node/CMakeLists.txt). A package without it would render other images than a
# source build of the same commit, so its absence stops the build.
get_filename_component(_look ${PROJECT_SOURCE_DIR}/.deps/robosuite-look REALPATH)
if(NOT EXISTS ${_look}/panda_mobile_look.xml)
  message(FATAL_ERROR "packaging: robosuite's look is missing (${_look}): run scripts/setup.sh or "
    "scripts/fetch_robosuite_assets.sh first")
endif()
install(DIRECTORY ${_look}/ DESTINATION ${_share}/robosuite-look)

# --- systemd: template unit, generator, system user -------------------------------------------
install(FILES ${_pkg_src}/openral-hal@.service DESTINATION lib/systemd/system)
install(PROGRAMS ${_pkg_src}/openral-hal-generator DESTINATION lib/systemd/system-generators)
install(FILES ${_pkg_src}/openral-hal.sysusers DESTINATION lib/sysusers.d RENAME openral-hal.conf)

# --- Man page, copyright ------------------------------------------------------------------------
find_program(OPENRAL_GZIP gzip REQUIRED)
add_custom_command(OUTPUT ${_pkg_gen}/panda_mobile_hal.1.gz
  COMMAND ${OPENRAL_GZIP} -9n -c ${_pkg_src}/panda_mobile_hal.1 > ${_pkg_gen}/panda_mobile_hal.1.gz
  DEPENDS ${_pkg_src}/panda_mobile_hal.1 VERBATIM)
add_custom_target(openral_man_page ALL DEPENDS ${_pkg_gen}/panda_mobile_hal.1.gz)
add_dependencies(panda_mobile_hal openral_man_page)  # build_package.sh builds only the node
install(FILES ${_pkg_gen}/panda_mobile_hal.1.gz DESTINATION share/man/man1)
install(FILES ${_pkg_src}/copyright DESTINATION share/doc/${OPENRAL_PACKAGE_NAME})

# --- Maintainer scripts and conffiles ------------------------------------------------------------
list(JOIN OPENRAL_PACKAGE_CONFFILES "\n" _conffiles)
file(WRITE ${_pkg_gen}/conffiles "${_conffiles}\n")
foreach(_s postinst prerm postrm)
  file(COPY ${_pkg_src}/debian/${_s} DESTINATION ${_pkg_gen}
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach()

# --- CPack -----------------------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ${OPENRAL_PACKAGE_NAME})
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "OpenRAL")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "panda_mobile HAL node: real-time ROS 2 / DDS driver for a mobile Franka Panda")
set(CPACK_PACKAGE_DESCRIPTION "The panda_mobile HAL node takes typed DDS action chunks in, runs one\n\
physics step (MuJoCo 2.2 or the digital twin) per real-time tick and publishes ROS 2 joint\n\
states and status. Ships the project's patched Cyclone DDS 0.10.5 in a private library\n\
directory, default configs in /etc/openral and a systemd template unit openral-hal@.service\n\
(an instance per robot namespace) that grants SCHED_FIFO and memory locking through limits.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_SET_DESTDIR ON)          # /etc/openral is absolute: stage it, never touch the host's /etc
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "OpenRAL maintainers <maintainers@users.noreply.github.com>")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE amd64)
execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE _arch OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE _arch_rc)
if(_arch_rc EQUAL 0 AND _arch)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${_arch})
endif()
set(CPACK_DEBIAN_FILE_NAME ${OPENRAL_PACKAGE_NAME}_${PROJECT_VERSION}_${CPACK_DEBIAN_PACKAGE_ARCHITECTURE}.deb)
# Depends from the ELF files' NEEDED entries; libddsc is satisfied by the package itself.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS_PRIVATE_DIRS ${CMAKE_INSTALL_PREFIX}/${OPENRAL_PACKAGE_LIBDIR})
# adduser: the postinst's fallback when systemd-sysusers is absent (a container without systemd).
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "systemd")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${_pkg_gen}/conffiles ${_pkg_gen}/postinst ${_pkg_gen}/prerm ${_pkg_gen}/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
