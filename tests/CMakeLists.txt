# Unit tests by component. Heavy template instantiations (the NLP with nested dual numbers,
# the Ipopt adapter) live in few translation units so a 2-core build stays quick.
find_package(Catch2 REQUIRED)
include(Catch)

function(mintime_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mintime::mintime mintime_warnings Catch2::Catch2WithMain)
  target_compile_features(${name} PRIVATE cxx_std_17)
  catch_discover_tests(${name} PROPERTIES LABELS unit)
endfunction()

mintime_add_test(test_integrators test_integrators.cpp)
mintime_add_test(test_derivatives test_derivatives.cpp)
mintime_add_test(test_solve test_solve.cpp)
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
