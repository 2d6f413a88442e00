# cmake -DMODE=find_package|add_subdirectory -DUSES=ltlf|learning|all ... -P run.cmake:
# configure, build and run the consumer project. find_package mode first installs the ltldiff
# build tree into WORK/prefix.
function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

file(REMOVE_RECURSE ${WORK})
set(config -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_BUILD_TYPE=Release -DUSES=${USES})
if(MODE STREQUAL "find_package")
  step(${CMAKE_COMMAND} --install ${LTLDIFF_BUILD} --prefix ${WORK}/prefix)
  step(${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/build ${config} -DCMAKE_PREFIX_PATH=${WORK}/prefix)
else()
  step(${CMAKE_COMMAND} -S ${CONSUMER} -B ${WORK}/build ${config} -DLTLDIFF_SOURCE=${LTLDIFF_SOURCE})
endif()
step(${CMAKE_COMMAND} --build ${WORK}/build)
step(${WORK}/build/consumer)

# The installed tool finds its helper executables (bin/ltldiff runs libexec/ltldiff/ltldiff-arm).
if(MODE STREQUAL "find_package" AND USES STREQUAL "all" AND EXISTS ${WORK}/prefix/bin/ltldiff)
  execute_process(COMMAND ${WORK}/prefix/bin/ltldiff task list RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "pick_meat")
    message(FATAL_ERROR "installed 'ltldiff task list' failed (${rc}):\n${out}\n${err}")
  endif()
endif()
