# The contents of the openral_client wheel (client/pyproject.toml, docs/python_package.md): the
# install component openral_wheel, which scikit-build-core installs into the wheel's root
# (site-packages once installed):
#   openral_hal.<abi>.so              RUNPATH $ORIGIN/openral_hal.libs
#   openral_hal.libs/                 the project's Cyclone DDS (libddsc, DDS Security plugins), as
#                                     auditwheel bundles a library: the wheel needs no Cyclone install
#   openral_*.py, openral_msgs/, ...  the generated tables and IDL types (<build>/python)
#   openral_client/data/              robot.yaml, tasks, the MJCF, the .msg files and the loopback
#                                     Cyclone config, in the checkout's layout (robot.yaml's relative
#                                     model: path holds; openral_client.process.DATA)
if(NOT OPENRAL_CYCLONEDDS STREQUAL "bundled")
  message(FATAL_ERROR "OPENRAL_WHEEL bundles the project's Cyclone DDS: needs OPENRAL_CYCLONEDDS=bundled")
endif()
if(NOT OPENRAL_PYTHON_DIR)
  message(FATAL_ERROR "OPENRAL_WHEEL: the Python IDL types are not generated (see the idl/ message above)")
endif()
set(_wheel openral_wheel)
set(_libs openral_hal.libs)
set(_data openral_client/data)

set_target_properties(openral_hal_py PROPERTIES INSTALL_RPATH "$ORIGIN/${_libs}")
install(TARGETS openral_hal_py LIBRARY DESTINATION . COMPONENT ${_wheel})

# One file per library under its SONAME: a wheel holds no symlinks.
file(GLOB _ddsc ${OPENRAL_CYCLONEDDS_PREFIX}/lib/libddsc.so.0.*)
install(FILES ${_ddsc} DESTINATION ${_libs} RENAME libddsc.so.0 COMPONENT ${_wheel})
foreach(_p auth ac crypto)
  install(FILES ${OPENRAL_CYCLONEDDS_PREFIX}/lib/libdds_security_${_p}.so DESTINATION ${_libs} COMPONENT ${_wheel})
endforeach()
# Cyclone's RUNPATH ($ORIGIN/../lib) names nothing in the wheel: every library looks beside itself
# (libddsc dlopens the plugins, the plugins need libddsc). Stripped as the Debian package's.
install(CODE "file(GLOB _f \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${_libs}/*.so*\")
foreach(_x IN LISTS _f)
  file(RPATH_SET FILE \"\${_x}\" NEW_RPATH \"\$ORIGIN\")
  execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-unneeded \"\${_x}\" COMMAND_ERROR_IS_FATAL ANY)
endforeach()" COMPONENT ${_wheel})

install(DIRECTORY ${OPENRAL_PYTHON_DIR}/ DESTINATION . COMPONENT ${_wheel}
  FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

install(FILES ${PROJECT_SOURCE_DIR}/config/panda_mobile/robot.yaml DESTINATION ${_data}/config/panda_mobile
  COMPONENT ${_wheel})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/panda_mobile/tasks DESTINATION ${_data}/config/panda_mobile
  COMPONENT ${_wheel} FILES_MATCHING PATTERN "*.yaml")
install(FILES ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml DESTINATION ${_data}/config COMPONENT ${_wheel})
install(DIRECTORY ${OPENRAL_SIM_MODEL_DIR}/ DESTINATION ${_data}/sim_backend/models COMPONENT ${_wheel})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/openral_msgs/msg DESTINATION ${_data}/idl/openral_msgs
  COMPONENT ${_wheel} FILES_MATCHING PATTERN "*.msg")
