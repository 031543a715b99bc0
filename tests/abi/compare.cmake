# SPDX-License-Identifier: GPL-3.0-or-later
# Runs two builds of tests/abi/consumer.c on the same sample and requires
# both to pass their checks and to print the same transcript:
#   cmake -DOLD=exe -DNEW=exe -DSAMPLE=file.svg -DWORK_DIR=dir -P compare.cmake
file(MAKE_DIRECTORY ${WORK_DIR})
foreach(which OLD NEW)
  execute_process(COMMAND ${${which}} ${SAMPLE} ${WORK_DIR} RESULT_VARIABLE rc
    OUTPUT_VARIABLE out_${which} ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${${which}} failed (${rc}):\n${out_${which}}\n${err}")
  endif()
  file(WRITE ${WORK_DIR}/${which}.txt "${out_${which}}")
endforeach()
if(NOT out_OLD STREQUAL out_NEW)
  execute_process(COMMAND diff -u ${WORK_DIR}/OLD.txt ${WORK_DIR}/NEW.txt OUTPUT_VARIABLE d)
  message(FATAL_ERROR "the transcripts of ${OLD} and ${NEW} differ:\n${d}")
endif()
message(STATUS "same transcript:\n${out_OLD}")
