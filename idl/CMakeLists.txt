# Every wire type, generated to C by idlc (and to Python for the tests when requested).
file(GLOB_RECURSE OPENRAL_IDL_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/msg/*.idl)
list(SORT OPENRAL_IDL_FILES)

# Registered without XTypes type information, as rmw_cyclonedds registers its types: Cyclone
# 0.10 cannot resolve Fast DDS 3's type objects, and a reader left unresolved never matches
# (docs/design.md §8); type identity is proven by the RIHS01 hash below instead. The bundled library is
# built without type discovery, so it has no type information to leave out (and its idlc no -t);
# a system Cyclone with type discovery gets NO_TYPE_INFO.
get_target_property(_cdds_includes CycloneDDS::ddsc INTERFACE_INCLUDE_DIRECTORIES)
find_file(OPENRAL_CDDS_FEATURES_H dds/features.h HINTS ${_cdds_includes} REQUIRED)  # Debian: include/<arch>/
file(STRINGS ${OPENRAL_CDDS_FEATURES_H} _cdds_type_discovery REGEX "^#define DDS_HAS_TYPE_DISCOVERY")
set(_no_type_info)
if(_cdds_type_discovery)
  set(_no_type_info NO_TYPE_INFO)
endif()
idlc_generate(TARGET openral_msgs_idl
  FILES ${OPENRAL_IDL_FILES}
  BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}
  WARNINGS no-implicit-extensibility
  ${_no_type_info})

# REP-2011 type hashes of every wire type, computed at build time from the .msg definitions
# (openral_msgs' own and the standard types') into a C++ header and a Python module.
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter)
file(GLOB_RECURSE OPENRAL_MSG_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/msg/*.msg)
list(SORT OPENRAL_MSG_FILES)
# A C++ header (openral_msgs/<hpp>) and a Python module (python/<py>) generated from `inputs` by
# idl/cmake/<script> as `script <args> --cpp <hpp> --py <py>`, under the target `name`.
function(openral_generate name script hpp py comment)
  cmake_parse_arguments(G "" "" "ARGS;INPUTS" ${ARGN})
  set(out_hpp ${CMAKE_CURRENT_BINARY_DIR}/openral_msgs/${hpp})
  set(out_py ${CMAKE_BINARY_DIR}/python/${py})
  add_custom_command(
    OUTPUT ${out_hpp} ${out_py}
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/${script} ${G_ARGS} --cpp ${out_hpp} --py ${out_py}
    DEPENDS ${G_INPUTS} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/${script} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generated_file.py
    COMMENT "${comment}"
    VERBATIM)
  add_custom_target(${name} DEPENDS ${out_hpp} ${out_py})
endfunction()

openral_generate(openral_type_hashes rihs01.py type_hashes.hpp openral_type_hashes.py
  "Computing RIHS01 type hashes from the .msg files"
  ARGS --root ${CMAKE_CURRENT_SOURCE_DIR} ${OPENRAL_MSG_FILES} INPUTS ${OPENRAL_MSG_FILES})
# Constants declared once in a .msg of openral_msgs, for C++ and Python, as rosidl gives them.
function(openral_msg_constants name msg hpp py comment)
  set(msg_file ${CMAKE_CURRENT_SOURCE_DIR}/openral_msgs/msg/${msg})
  openral_generate(${name} msg_constants.py ${hpp} ${py} "${comment}" ARGS --msg ${msg_file} INPUTS ${msg_file})
endfunction()
# The drop reasons (DropReason), the episode reset's result codes, the control modes (Mode) and
# the chunk limits (chunk count, name length, horizon).
openral_msg_constants(openral_drop_reasons DropEvent.msg drop_event_constants.hpp openral_drop_reasons.py
  "Drop reasons from DropEvent.msg's constants")
openral_msg_constants(openral_reset_results ResetRequest.msg reset_request_constants.hpp openral_reset_results.py
  "Reset results from ResetRequest.msg's constants")
openral_msg_constants(openral_modes ActionChunk.msg action_chunk_constants.hpp openral_modes.py
  "Control modes from ActionChunk.msg's constants")
openral_msg_constants(openral_chunk_limits ChunkHeader.msg chunk_header_constants.hpp openral_chunk_limits.py
  "Chunk limits from ChunkHeader.msg's constants")
# The topic table for the node and the benchmark client (C++), and the clients (Python).
set(_topics ${CMAKE_CURRENT_SOURCE_DIR}/topics.json)
openral_generate(openral_topics topics.py topics.hpp openral_topics.py
  "Topic table from idl/topics.json" ARGS --json ${_topics} INPUTS ${_topics})
# The wire's joint names in wire order, for the node, the tools and the clients.
set(_joints ${CMAKE_CURRENT_SOURCE_DIR}/joints.json)
openral_generate(openral_joints joints.py joints.hpp openral_joints.py
  "Wire joint table from idl/joints.json" ARGS --json ${_joints} INPUTS ${_joints})
# The components of each chunk row an action layout reads, for the description parser and the
# Python dispatcher.
set(_row_fields ${CMAKE_CURRENT_SOURCE_DIR}/row_fields.json)
openral_generate(openral_row_fields row_fields.py row_fields.hpp openral_row_fields.py
  "Layout source fields from idl/row_fields.json" ARGS --json ${_row_fields} INPUTS ${_row_fields})

# Compiled once into one static library (idlc_generate's target would recompile them in every
# consumer).
add_library(openral_msgs STATIC)
target_link_libraries(openral_msgs PRIVATE openral_msgs_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(openral_msgs PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
add_dependencies(openral_msgs openral_type_hashes openral_drop_reasons openral_reset_results
  openral_modes openral_chunk_limits openral_topics openral_joints openral_row_fields)
add_library(openral::msgs ALIAS openral_msgs)

set(OPENRAL_IDL_FILES ${OPENRAL_IDL_FILES} PARENT_SCOPE)

# Python classes from the same IDL (`idlc -l py`, the cyclonedds Python package's generator),
# into ${CMAKE_BINARY_DIR}/python next to the openral_hal module. The script checks every
# expected module, because idlc exits 0 having produced nothing when the generator is missing.
# A plain `cmake -S . -B build` with an interpreter that lacks the cyclonedds package builds
# everything else and says so; scripts/setup.sh sets OPENRAL_REQUIRE_PYTHON_TYPES so that there
# a missing generator stops the configure.
option(OPENRAL_REQUIRE_PYTHON_TYPES "Fail the configure if the Python IDL types cannot be generated" OFF)
set(_openral_py_types OFF)
if(OPENRAL_BUILD_PYTHON)
  find_package(Python 3.8 REQUIRED COMPONENTS Interpreter)
  find_program(OPENRAL_IDLC idlc REQUIRED)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import cyclonedds.__idlc__"
    RESULT_VARIABLE _openral_cdds_py OUTPUT_QUIET ERROR_QUIET)
  if(_openral_cdds_py EQUAL 0)
    set(_openral_py_types ON)
  else()
    set(_why "${Python_EXECUTABLE} has no cyclonedds package (idlc -l py needs it). Run "
      "scripts/setup.sh, or configure with -DPython_EXECUTABLE=<venv>/bin/python.")
    if(OPENRAL_REQUIRE_PYTHON_TYPES)
      message(FATAL_ERROR "Python IDL types: " ${_why})
    endif()
    message(WARNING "Python IDL types not generated: " ${_why})
  endif()
endif()
if(_openral_py_types)

  set(OPENRAL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
  set(_openral_py_outputs)
  foreach(_f IN LISTS OPENRAL_IDL_FILES)
    file(RELATIVE_PATH _rel ${CMAKE_CURRENT_SOURCE_DIR} ${_f})
    get_filename_component(_dir ${_rel} DIRECTORY)
    get_filename_component(_name ${_f} NAME_WE)
    list(APPEND _openral_py_outputs ${OPENRAL_PYTHON_DIR}/${_dir}/dds_/_${_name}.py)
  endforeach()
  string(REPLACE ";" "|" _openral_idl_arg "${OPENRAL_IDL_FILES}")
  set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/openral_msgs_py.stamp)
  add_custom_command(
    OUTPUT ${_stamp} ${_openral_py_outputs}
    COMMAND ${CMAKE_COMMAND}
      -DIDLC=${OPENRAL_IDLC} -DPYTHON=${Python_EXECUTABLE}
      -DBASE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DOUT_DIR=${OPENRAL_PYTHON_DIR}
      "-DFILES=${_openral_idl_arg}" -DSTAMP=${_stamp}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_python.cmake
    DEPENDS ${OPENRAL_IDL_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/generate_python.cmake
    COMMENT "Generating Python IDL types (idlc -l py) into ${OPENRAL_PYTHON_DIR}"
    VERBATIM)
  add_custom_target(openral_msgs_py ALL DEPENDS ${_stamp})
  set(OPENRAL_PYTHON_DIR ${OPENRAL_PYTHON_DIR} PARENT_SCOPE)
endif()
