# ctest driver: install the build to WORK_DIR/prefix, configure + build the example plugin
# (SOURCE_DIR = examples/flight_plugin, a project of its own) against it with
# find_package(throwkit), then run the installed conformance runner on it.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build -j2)
run(${WORK_DIR}/prefix/bin/throwkit-conformance ${WORK_DIR}/build/libexample_linear_drag.so
    --config ${WORK_DIR}/prefix/share/throwkit/configs/panda_ball.yaml)
