# A downstream project that uses an installed primer exactly as a user would: header-only
# (consumer) and compiled (readme_example).
# Built and run by tests/consumer_test.cmake against a fresh install of the current build.
cmake_minimum_required(VERSION 3.16)
project(primer_consumer LANGUAGES CXX)

find_package(primer CONFIG REQUIRED)
message(STATUS "primer ${primer_VERSION} from ${primer_DIR}")

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE primer::primer)

# The README's controller example (extracted by consumer_test.cmake), so the README stays true,
# built the way the README recommends: against the compiled library.
if(README_EXAMPLE)
  add_executable(readme_example ${README_EXAMPLE})
  target_link_libraries(readme_example PRIVATE primer::compiled)
endif()
