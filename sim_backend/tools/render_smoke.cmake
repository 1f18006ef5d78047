# ctest driver for render_frames_smoke: panda_mobile_render --check (headless GL), then the PNGs
# must exist and be real PNGs of some size.
file(REMOVE_RECURSE ${OUT})
execute_process(
  COMMAND ${TOOL} --model ${MODEL} --states ${STATES} --out ${OUT} --width 320 --height 240 --check
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "panda_mobile_render exited with ${rc}")
endif()
foreach(stem home reach)
  set(png ${OUT}/${stem}.png)
  if(NOT EXISTS ${png})
    message(FATAL_ERROR "${png} was not written")
  endif()
  file(SIZE ${png} size)
  if(size LESS 2000)
    message(FATAL_ERROR "${png} is only ${size} bytes")
  endif()
  file(READ ${png} magic LIMIT 8 HEX)
  if(NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${png} is not a PNG (starts with ${magic})")
  endif()
endforeach()
