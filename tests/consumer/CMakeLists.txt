# Minimal downstream project: checks that an installed mintime package is
# usable through find_package(mintime CONFIG REQUIRED).
# Built and run by the ctest test `package_consumer` (cmake/ConsumerTest.cmake).
cmake_minimum_required(VERSION 3.16)
project(mintime_consumer LANGUAGES CXX)

option(MINTIME_CONSUMER_WERROR "Build the consumer with -Werror" OFF)

find_package(mintime CONFIG REQUIRED)
message(STATUS "mintime ${mintime_VERSION} from ${mintime_DIR}")

add_executable(mintime_consumer main.cpp)
target_link_libraries(mintime_consumer PRIVATE mintime::mintime)
target_compile_features(mintime_consumer PRIVATE cxx_std_17)

# Strict warnings: dependency headers (Eigen, Ipopt, installed mintime) come
# in through imported targets and must therefore be SYSTEM includes.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(mintime_consumer PRIVATE -Wall -Wextra -Wpedantic
    $<$<BOOL:${MINTIME_CONSUMER_WERROR}>:-Werror>)
endif()
