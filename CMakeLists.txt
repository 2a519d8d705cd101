cmake_minimum_required(VERSION 3.16)

project(mintime VERSION 0.1.0 LANGUAGES CXX)

# PROJECT_IS_TOP_LEVEL only exists from CMake 3.21 on.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(MINTIME_IS_TOP_LEVEL ON)
else()
  set(MINTIME_IS_TOP_LEVEL OFF)
endif()

# Default to Release for single-config generators when we are the top-level project.
get_property(_mintime_multi_config GLOBAL PROPERTY GENERATOR_IS_MULTI_CONFIG)
if(MINTIME_IS_TOP_LEVEL AND NOT _mintime_multi_config AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING
      "Build type (Debug, Release, RelWithDebInfo, MinSizeRel)" FORCE)
  set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS
               Debug Release RelWithDebInfo MinSizeRel)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
option(MINTIME_BUILD_TESTS "Build the mintime tests" ${MINTIME_IS_TOP_LEVEL})
option(MINTIME_BUILD_EXAMPLES "Build the mintime examples" ON)
# Off by default: the benchmarks take as long to build as the tests and are run on purpose.
option(MINTIME_BUILD_BENCHMARKS "Build the mintime benchmarks (ctest -L benchmark)" OFF)
option(MINTIME_WERROR "Treat compiler warnings as errors in mintime's own targets" OFF)
option(MINTIME_GPL_SUITESPARSE "Link CHOLMOD and UMFPACK (GPL code in SuiteSparse 5.x) for the native solver's KKT backends" ON)

set(MINTIME_INSTALL_CMAKEDIR "lib/cmake/mintime" CACHE STRING
    "Install directory (relative to the prefix) for the mintime CMake package files")

# ---------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# The Ipopt backend is optional: on when Ipopt is found (cmake/FindIpopt.cmake -> mintime::ipopt).
# -DMINTIME_WITH_IPOPT=OFF (or -DCMAKE_DISABLE_FIND_PACKAGE_Ipopt=ON) builds the native solver alone.
find_package(Ipopt)
option(MINTIME_WITH_IPOPT "Build and link the Ipopt backend" ${Ipopt_FOUND})
if(MINTIME_WITH_IPOPT AND NOT Ipopt_FOUND)
  message(FATAL_ERROR "MINTIME_WITH_IPOPT is ON but Ipopt was not found: install it (Debian: coinor-libipopt-dev) or configure with -DMINTIME_WITH_IPOPT=OFF")
endif()
message(STATUS "mintime: Ipopt backend ${MINTIME_WITH_IPOPT}, GPL SuiteSparse modules ${MINTIME_GPL_SUITESPARSE}")
# The native solver's KKT backends (cmake/FindSuiteSparse.cmake -> SuiteSparse::<module>).
if(MINTIME_GPL_SUITESPARSE)
  set(MINTIME_SUITESPARSE_COMPONENTS CHOLMOD KLU UMFPACK)
else()
  set(MINTIME_SUITESPARSE_COMPONENTS KLU)
endif()
find_package(SuiteSparse REQUIRED COMPONENTS ${MINTIME_SUITESPARSE_COMPONENTS})
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)

# ---------------------------------------------------------------------------
# The header-only library
# ---------------------------------------------------------------------------
add_library(mintime INTERFACE)
add_library(mintime::mintime ALIAS mintime)
target_include_directories(mintime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(mintime INTERFACE cxx_std_17)
target_link_libraries(mintime INTERFACE Eigen3::Eigen SuiteSparse::KLU Threads::Threads)
if(MINTIME_WITH_IPOPT)
  # dlsym in the MUMPS call serialisation needs libdl.
  target_link_libraries(mintime INTERFACE mintime::ipopt ${CMAKE_DL_LIBS})
  target_compile_definitions(mintime INTERFACE MINTIME_WITH_IPOPT=1)
endif()
if(MINTIME_GPL_SUITESPARSE)
  target_link_libraries(mintime INTERFACE SuiteSparse::CHOLMOD SuiteSparse::UMFPACK)
else()
  target_compile_definitions(mintime INTERFACE MINTIME_WITHOUT_GPL_SUITESPARSE)
endif()

# Warning flags for the project's own targets (tests, examples, benchmarks).
# Not linked into `mintime` itself and never installed/exported.
add_library(mintime_warnings INTERFACE)
if(MSVC)
  target_compile_options(mintime_warnings INTERFACE /W4 $<$<BOOL:${MINTIME_WERROR}>:/WX>)
else()
  target_compile_options(mintime_warnings INTERFACE
    -Wall -Wextra -Wpedantic $<$<BOOL:${MINTIME_WERROR}>:-Werror>)
endif()

# ---------------------------------------------------------------------------
# Tests, examples, benchmarks
# ---------------------------------------------------------------------------
if(MINTIME_IS_TOP_LEVEL)
  include(CTest)  # defines BUILD_TESTING (default ON) and calls enable_testing()
elseif(MINTIME_BUILD_TESTS)
  enable_testing()
  set(BUILD_TESTING ON)
endif()

set(_mintime_testing OFF)
if(MINTIME_BUILD_TESTS AND BUILD_TESTING)
  set(_mintime_testing ON)
endif()

if(_mintime_testing AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
if(MINTIME_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
# The benchmarks measure the native solver against Ipopt, so they need it.
if(MINTIME_BUILD_BENCHMARKS AND MINTIME_WITH_IPOPT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
elseif(MINTIME_BUILD_BENCHMARKS)
  message(STATUS "mintime: benchmarks skipped (they compare against Ipopt, which this build leaves out)")
endif()

# ---------------------------------------------------------------------------
# Install / package
# ---------------------------------------------------------------------------
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/mintime
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

install(TARGETS mintime EXPORT mintimeTargets)
install(EXPORT mintimeTargets
        NAMESPACE mintime::
        DESTINATION ${MINTIME_INSTALL_CMAKEDIR})

configure_package_config_file(
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/mintimeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mintimeConfig.cmake
  INSTALL_DESTINATION ${MINTIME_INSTALL_CMAKEDIR})
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/mintimeConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion
  ARCH_INDEPENDENT)

install(FILES
          ${CMAKE_CURRENT_BINARY_DIR}/mintimeConfig.cmake
          ${CMAKE_CURRENT_BINARY_DIR}/mintimeConfigVersion.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindSuiteSparse.cmake
        DESTINATION ${MINTIME_INSTALL_CMAKEDIR})
if(MINTIME_WITH_IPOPT)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindIpopt.cmake DESTINATION ${MINTIME_INSTALL_CMAKEDIR})
endif()
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# ---------------------------------------------------------------------------
# Package consumer test: install to a staging prefix, then build and run
# tests/consumer against it with find_package(mintime CONFIG REQUIRED).
# ---------------------------------------------------------------------------
if(_mintime_testing)
  add_test(NAME package_consumer
    COMMAND ${CMAKE_COMMAND}
      -DMINTIME_BINARY_DIR=${PROJECT_BINARY_DIR}
      -DSTAGE_DIR=${PROJECT_BINARY_DIR}/package_consumer/stage
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/tests/consumer
      -DCONSUMER_BINARY_DIR=${PROJECT_BINARY_DIR}/package_consumer/build
      -DCONSUMER_CONFIG=$<CONFIG>
      -DCONSUMER_WERROR=${MINTIME_WERROR}
      -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
      -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
      -DCMAKE_GENERATOR_PLATFORM=${CMAKE_GENERATOR_PLATFORM}
      -DCMAKE_GENERATOR_TOOLSET=${CMAKE_GENERATOR_TOOLSET}
      -DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ConsumerTest.cmake)
  set_tests_properties(package_consumer PROPERTIES
    LABELS package
    TIMEOUT 600)
endif()
