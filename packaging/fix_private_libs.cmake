# Install-time fix-up of the private Cyclone DDS (install(SCRIPT) from openral_package.cmake, which
# sets OPENRAL_PRIVATE_LIBDIR and OPENRAL_STRIP first). Cyclone's build gives libddsc and its
# plugins RUNPATH $ORIGIN/../lib, which names /usr/lib/lib once installed: libddsc needs none (its
# dependencies are system libraries), the plugins need their own directory (libddsc beside them).
set(_dir "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/${OPENRAL_PRIVATE_LIBDIR}")
file(GLOB _ddsc LIST_DIRECTORIES false "${_dir}/libddsc.so.0.*")
file(GLOB _plugins LIST_DIRECTORIES false "${_dir}/libdds_security_*.so")
foreach(_f IN LISTS _ddsc)
  file(RPATH_REMOVE FILE "${_f}")
endforeach()
foreach(_f IN LISTS _plugins)
  file(RPATH_SET FILE "${_f}" NEW_RPATH "$ORIGIN")
endforeach()
if(CMAKE_INSTALL_DO_STRIP AND OPENRAL_STRIP)
  foreach(_f IN LISTS _ddsc _plugins)
    execute_process(COMMAND "${OPENRAL_STRIP}" --strip-unneeded "${_f}" RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "strip ${_f} failed")
    endif()
  endforeach()
endif()
