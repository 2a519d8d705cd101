# Package consumer check, run by the ctest test `package_consumer`:
#   cmake -DMINTIME_BINARY_DIR=... -DSTAGE_DIR=... -DCONSUMER_SOURCE_DIR=...
#         -DCONSUMER_BINARY_DIR=... [-DCONSUMER_CONFIG=Release]
#         [-DCONSUMER_WERROR=ON] [-DCMAKE_CXX_COMPILER=...]
#         [-DCMAKE_GENERATOR=... -DCMAKE_GENERATOR_PLATFORM=...
#          -DCMAKE_GENERATOR_TOOLSET=... -DCMAKE_MAKE_PROGRAM=...]
#         -P ConsumerTest.cmake
#
# 1. installs the mintime build tree to STAGE_DIR,
# 2. configures CONSUMER_SOURCE_DIR (tests/consumer) with
#    CMAKE_PREFIX_PATH=STAGE_DIR into a fresh CONSUMER_BINARY_DIR,
# 3. builds it,
# 4. runs `mintime_consumer`; any failure fails the test.

foreach(_var MINTIME_BINARY_DIR STAGE_DIR CONSUMER_SOURCE_DIR CONSUMER_BINARY_DIR)
  if(NOT DEFINED ${_var} OR "${${_var}}" STREQUAL "")
    message(FATAL_ERROR "package_consumer: ${_var} must be given with -D${_var}=...")
  endif()
endforeach()

set(_config_args "")
if(DEFINED CONSUMER_CONFIG AND NOT CONSUMER_CONFIG STREQUAL "")
  set(_config_args --config "${CONSUMER_CONFIG}")
endif()

# --- 1. install ----------------------------------------------------------------
message(STATUS "package_consumer [1/4] install ${MINTIME_BINARY_DIR} -> ${STAGE_DIR}")
file(REMOVE_RECURSE "${STAGE_DIR}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" --install "${MINTIME_BINARY_DIR}"
          --prefix "${STAGE_DIR}" ${_config_args}
  RESULT_VARIABLE _rv)
if(NOT _rv EQUAL 0)
  message(FATAL_ERROR
    "package_consumer: step 1/4 FAILED: `cmake --install ${MINTIME_BINARY_DIR} "
    "--prefix ${STAGE_DIR}` returned '${_rv}'.")
endif()

# --- 2. configure the consumer ---------------------------------------------------
message(STATUS "package_consumer [2/4] configure ${CONSUMER_SOURCE_DIR} -> ${CONSUMER_BINARY_DIR}")
file(REMOVE_RECURSE "${CONSUMER_BINARY_DIR}")

set(_configure_args
  -S "${CONSUMER_SOURCE_DIR}"
  -B "${CONSUMER_BINARY_DIR}"
  "-DCMAKE_PREFIX_PATH=${STAGE_DIR}"
  # Only the staged package may satisfy find_package(mintime).
  -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
  -DCMAKE_FIND_PACKAGE_NO_SYSTEM_PACKAGE_REGISTRY=ON)
if(DEFINED CMAKE_GENERATOR AND NOT CMAKE_GENERATOR STREQUAL "")
  list(APPEND _configure_args -G "${CMAKE_GENERATOR}")
endif()
if(DEFINED CMAKE_GENERATOR_PLATFORM AND NOT CMAKE_GENERATOR_PLATFORM STREQUAL "")
  list(APPEND _configure_args -A "${CMAKE_GENERATOR_PLATFORM}")
endif()
if(DEFINED CMAKE_GENERATOR_TOOLSET AND NOT CMAKE_GENERATOR_TOOLSET STREQUAL "")
  list(APPEND _configure_args -T "${CMAKE_GENERATOR_TOOLSET}")
endif()
if(DEFINED CMAKE_MAKE_PROGRAM AND NOT CMAKE_MAKE_PROGRAM STREQUAL "")
  list(APPEND _configure_args "-DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}")
endif()
if(DEFINED CMAKE_CXX_COMPILER AND NOT CMAKE_CXX_COMPILER STREQUAL "")
  list(APPEND _configure_args "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}")
endif()
if(DEFINED CONSUMER_CONFIG AND NOT CONSUMER_CONFIG STREQUAL "")
  list(APPEND _configure_args "-DCMAKE_BUILD_TYPE=${CONSUMER_CONFIG}")
endif()
if(CONSUMER_WERROR)
  list(APPEND _configure_args -DMINTIME_CONSUMER_WERROR=ON)
endif()

execute_process(
  COMMAND "${CMAKE_COMMAND}" ${_configure_args}
  RESULT_VARIABLE _rv)
if(NOT _rv EQUAL 0)
  message(FATAL_ERROR
    "package_consumer: step 2/4 FAILED: configuring the consumer project "
    "${CONSUMER_SOURCE_DIR} with CMAKE_PREFIX_PATH=${STAGE_DIR} returned '${_rv}' "
    "(find_package(mintime CONFIG REQUIRED) or one of its dependencies failed?).")
endif()

# The package must have come from the staging prefix, not from elsewhere.
file(STRINGS "${CONSUMER_BINARY_DIR}/CMakeCache.txt" _mintime_dir_line
     REGEX "^mintime_DIR:")
string(REGEX REPLACE "^mintime_DIR:[A-Z]+=" "" _mintime_dir "${_mintime_dir_line}")
file(TO_CMAKE_PATH "${STAGE_DIR}" _stage_norm)
string(FIND "${_mintime_dir}" "${_stage_norm}/" _pos)
if(NOT _pos EQUAL 0)
  message(FATAL_ERROR
    "package_consumer: step 2/4 FAILED: the consumer found mintime in "
    "'${_mintime_dir}', not in the staging prefix '${_stage_norm}'.")
endif()

# --- 3. build ------------------------------------------------------------------
message(STATUS "package_consumer [3/4] build ${CONSUMER_BINARY_DIR}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" --build "${CONSUMER_BINARY_DIR}" ${_config_args}
  RESULT_VARIABLE _rv)
if(NOT _rv EQUAL 0)
  message(FATAL_ERROR
    "package_consumer: step 3/4 FAILED: building the consumer project in "
    "${CONSUMER_BINARY_DIR} returned '${_rv}'.")
endif()

# --- 4. run --------------------------------------------------------------------
set(_exe "")
foreach(_candidate
    "${CONSUMER_BINARY_DIR}/mintime_consumer${CMAKE_EXECUTABLE_SUFFIX}"
    "${CONSUMER_BINARY_DIR}/mintime_consumer.exe"
    "${CONSUMER_BINARY_DIR}/${CONSUMER_CONFIG}/mintime_consumer${CMAKE_EXECUTABLE_SUFFIX}"
    "${CONSUMER_BINARY_DIR}/${CONSUMER_CONFIG}/mintime_consumer.exe")
  if(EXISTS "${_candidate}" AND NOT IS_DIRECTORY "${_candidate}")
    set(_exe "${_candidate}")
    break()
  endif()
endforeach()
if(_exe STREQUAL "")
  message(FATAL_ERROR
    "package_consumer: step 4/4 FAILED: executable mintime_consumer not found "
    "in ${CONSUMER_BINARY_DIR}.")
endif()

message(STATUS "package_consumer [4/4] run ${_exe}")
execute_process(
  COMMAND "${_exe}"
  WORKING_DIRECTORY "${CONSUMER_BINARY_DIR}"
  RESULT_VARIABLE _rv)
if(NOT _rv EQUAL 0)
  message(FATAL_ERROR
    "package_consumer: step 4/4 FAILED: ${_exe} exited with '${_rv}'.")
endif()

message(STATUS "package_consumer: OK")
