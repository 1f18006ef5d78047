# Generate Python classes from the project's IDL with `idlc -l py` (one definition of every wire
# type for C and Python), and verify the result: idlc exits 0 having produced nothing when it
# cannot load its py generator, so every expected module and class is checked here.
#
# Run as: cmake -DIDLC=<idlc> -DPYTHON=<python with the cyclonedds package> -DBASE_DIR=<idl/>
#               -DOUT_DIR=<dir> -DFILES=<idl files, '|'-separated> -DSTAMP=<file> -P <this file>
foreach(var IDLC PYTHON BASE_DIR OUT_DIR FILES STAMP)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "generate_python.cmake: ${var} is not set")
  endif()
endforeach()

# idlc finds its py generator by running `python3 -m cyclonedds.__idlc__`, so the interpreter
# that has the cyclonedds package must come first on PATH.
get_filename_component(python_bin "${PYTHON}" DIRECTORY)
set(ENV{PATH} "${python_bin}:$ENV{PATH}")
execute_process(COMMAND "${python_bin}/python3" -m cyclonedds.__idlc__
  RESULT_VARIABLE rc OUTPUT_VARIABLE plugin ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR
    "idlc's Python generator is not available: '${python_bin}/python3 -m cyclonedds.__idlc__' "
    "failed (${rc}): ${err}\nInstall the cyclonedds==0.10.2 Python package (scripts/setup.sh) and "
    "configure with -DPython_EXECUTABLE=<that venv>/bin/python.")
endif()

string(REPLACE "|" ";" files "${FILES}")
set(packages)
foreach(f IN LISTS files)
  file(RELATIVE_PATH rel "${BASE_DIR}" "${f}")
  string(REGEX MATCH "^[^/]+" pkg "${rel}")
  list(APPEND packages ${pkg})
endforeach()
list(REMOVE_DUPLICATES packages)
# Start clean so a removed IDL file cannot leave a stale module behind (idlc merges each
# package's __init__.py through a manifest, so files are generated one by one into one tree).
foreach(pkg IN LISTS packages)
  file(REMOVE_RECURSE "${OUT_DIR}/${pkg}")
endforeach()
file(MAKE_DIRECTORY "${OUT_DIR}")

set(checks "")
foreach(f IN LISTS files)
  file(RELATIVE_PATH rel "${BASE_DIR}" "${f}")
  get_filename_component(name "${f}" NAME_WE)
  get_filename_component(subdir "${rel}" DIRECTORY)  # <pkg>/msg
  # The py backend ignores -o and writes the module tree into its working directory.
  execute_process(COMMAND "${IDLC}" -l py -I "${BASE_DIR}" "${f}"
    WORKING_DIRECTORY "${OUT_DIR}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(expected "${OUT_DIR}/${subdir}/dds_/_${name}.py")
  if(NOT rc EQUAL 0 OR NOT EXISTS "${expected}")
    message(FATAL_ERROR
      "idlc -l py failed for ${rel} (exit ${rc}); expected ${expected}\n${out}${err}")
  endif()
  string(REPLACE "/" "." module "${subdir}.dds_")
  string(APPEND checks "import ${module} as m; assert hasattr(m, '${name}_'), '${module}.${name}_'\n")
endforeach()

# Every class must be importable from its package (the merged __init__.py).
execute_process(COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${OUT_DIR}"
  "${PYTHON}" -c "${checks}"
  WORKING_DIRECTORY "${OUT_DIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "generated Python IDL types do not import:\n${out}${err}")
endif()
list(LENGTH files n)
file(WRITE "${STAMP}" "${n} IDL files -> ${OUT_DIR}\n")
