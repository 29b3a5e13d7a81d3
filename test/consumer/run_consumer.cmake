# Installs the built ealio into a scratch prefix, then configures, builds and runs the consumer
# project against it with find_package(ealio).
file(REMOVE_RECURSE "${WORK_DIR}")
set(_prefix "${WORK_DIR}/prefix")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${EALIO_BINARY_DIR}" --prefix "${_prefix}"
  RESULT_VARIABLE _rc OUTPUT_QUIET)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "install of ealio failed (${_rc})")
endif()
set(_flags "")
if(SANITIZERS)
  # The same instrumentation and Eigen allocation rule as the installed libraries.
  set(_flags "-fsanitize=${SANITIZERS} -DEIGEN_MALLOC_ALREADY_ALIGNED=1")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
  -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
  "-DCMAKE_CXX_FLAGS=${_flags}" "-DCMAKE_EXE_LINKER_FLAGS=${_flags}"
  RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer failed (${_rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/build" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "building the consumer failed (${_rc})")
endif()
execute_process(COMMAND "${WORK_DIR}/build/ealio_consumer" RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "the consumer failed (${_rc})")
endif()
