# quickstart: the README's snippet. rocket, van_der_pol, servo: Sections III-A, III-B and III-C of
# the paper; dc_motor, obstacle: path constraints; time_energy: the hybrid objective. Each is a single .cpp on top of the
# presentation helpers in common/ (flags, summaries, JSON, gnuplot figures). Only these use CLI11
# and nlohmann-json (Debian: libcli11-dev, nlohmann-json3-dev); the library itself does not.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

function(mintime_add_example name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE mintime::mintime mintime_warnings ${ARGN})
  target_compile_features(${name} PRIVATE cxx_std_17)
  # Pin the language to ISO C++17 (not a newer compiler default, not GNU extensions), and keep
  # the binaries in build/examples/ even for multi-config generators.
  set_target_properties(${name} PROPERTIES
    CXX_STANDARD 17
    CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF
    RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    RUNTIME_OUTPUT_DIRECTORY_DEBUG ${CMAKE_CURRENT_BINARY_DIR}
    RUNTIME_OUTPUT_DIRECTORY_RELEASE ${CMAKE_CURRENT_BINARY_DIR}
    RUNTIME_OUTPUT_DIRECTORY_RELWITHDEBINFO ${CMAKE_CURRENT_BINARY_DIR}
    RUNTIME_OUTPUT_DIRECTORY_MINSIZEREL ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

mintime_add_example(quickstart)
foreach(example rocket van_der_pol servo dc_motor obstacle time_energy)
  mintime_add_example(${example} CLI11::CLI11 nlohmann_json::nlohmann_json)
endforeach()

# The README's snippet is quickstart.cpp; the tests run it and check that the two agree.
if(_mintime_testing)
  add_test(NAME quickstart COMMAND quickstart)
  add_test(NAME readme_snippet COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
           -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/quickstart.cpp -P ${PROJECT_SOURCE_DIR}/cmake/ReadmeSnippet.cmake)
  set_tests_properties(quickstart readme_snippet PROPERTIES LABELS example)
endif()
