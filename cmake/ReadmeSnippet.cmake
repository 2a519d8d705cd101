# Checks that the README's "Using it" code block is examples/quickstart.cpp, line for line,
# so the snippet users copy is the program the tests build and run.
#   cmake -DREADME=README.md -DSOURCE=examples/quickstart.cpp -P ReadmeSnippet.cmake
file(READ "${README}" readme)
string(FIND "${readme}" "## Using it" at)
if(at LESS 0)
  message(FATAL_ERROR "readme_snippet: no '## Using it' section in ${README}")
endif()
string(SUBSTRING "${readme}" ${at} -1 readme)
string(FIND "${readme}" "```cpp\n" open)
if(open LESS 0)
  message(FATAL_ERROR "readme_snippet: no ```cpp block after '## Using it' in ${README}")
endif()
math(EXPR open "${open} + 7")
string(SUBSTRING "${readme}" ${open} -1 readme)
string(FIND "${readme}" "```" close)
string(SUBSTRING "${readme}" 0 ${close} snippet)
file(READ "${SOURCE}" source)
if(NOT snippet STREQUAL source)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/readme_snippet.cpp" "${snippet}")
  message(FATAL_ERROR "readme_snippet: the README's code block differs from ${SOURCE}; "
                      "compare ${CMAKE_CURRENT_BINARY_DIR}/readme_snippet.cpp with it")
endif()
message(STATUS "readme_snippet: the README's code block is ${SOURCE}")
