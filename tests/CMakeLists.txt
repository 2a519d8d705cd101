# Unit tests by component. Heavy template instantiations (the NLP with nested dual numbers,
# the Ipopt adapter) live in few translation units so a 2-core build stays quick.
# Catch2 v2 (Debian 12) or v3 (Debian 13, Ubuntu 24.04); tests/catch.hpp hides the difference.
find_package(Catch2 REQUIRED)
include(Catch)
string(REGEX MATCH "^[0-9]+" MINTIME_CATCH2_MAJOR "${Catch2_VERSION}")
if(NOT MINTIME_CATCH2_MAJOR)
  message(FATAL_ERROR "Catch2 was found but reports no version (Catch2_VERSION='${Catch2_VERSION}')")
endif()
message(STATUS "Catch2 ${Catch2_VERSION}: tests built against its v${MINTIME_CATCH2_MAJOR} headers")

function(mintime_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mintime::mintime mintime_warnings Catch2::Catch2WithMain)
  target_compile_features(${name} PRIVATE cxx_std_17)
  target_compile_definitions(${name} PRIVATE MINTIME_CATCH2_MAJOR=${MINTIME_CATCH2_MAJOR})
  catch_discover_tests(${name} PROPERTIES LABELS unit)
endfunction()

mintime_add_test(test_integrators test_integrators.cpp)
mintime_add_test(test_options test_options.cpp)
mintime_add_test(test_derivatives test_derivatives.cpp)
mintime_add_test(test_paper_problems test_paper_problems.cpp)
mintime_add_test(test_zoo test_zoo.cpp)
if(MINTIME_WITH_IPOPT)
  mintime_add_test(test_ipopt_adapter test_ipopt_adapter.cpp)
endif()
mintime_add_test(test_multistage test_multistage.cpp)
mintime_add_test(test_control test_control.cpp)
mintime_add_test(test_stress test_stress.cpp)
mintime_add_test(test_native test_native.cpp)
mintime_add_test(test_interior_point_parts test_interior_point_parts.cpp)
mintime_add_test(test_parallel test_parallel.cpp)
# Replaces operator new and interposes malloc to count allocations: its own executable, and
# not built where a sanitizer owns the allocator.
option(MINTIME_ALLOCATION_TESTS "Build the allocation-counting test (off under sanitizers)" ON)
if(MINTIME_ALLOCATION_TESTS)
  mintime_add_test(test_realtime test_realtime.cpp)
endif()
