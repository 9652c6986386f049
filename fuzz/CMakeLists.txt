# libFuzzer targets (tools/fuzz.sh; CMake option PRIMER_BUILD_FUZZ, off by default). Clang only:
# -fsanitize=fuzzer,address,undefined. Eigen's bounds assertions stay on (no NDEBUG here), so an
# out-of-range index inside primer aborts the run like a sanitizer report does.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PRIMER_BUILD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(console_bridge REQUIRED)
set(PRIMER_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(t fuzz_urdf fuzz_gait)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE primer::primer primer_warnings)
  target_compile_options(${t} PRIVATE ${PRIMER_FUZZ_FLAGS} -g -O1 -UNDEBUG)
  target_link_options(${t} PRIVATE ${PRIMER_FUZZ_FLAGS})
endforeach()
target_link_libraries(fuzz_urdf PRIVATE ${console_bridge_LIBRARIES})
target_include_directories(fuzz_urdf SYSTEM PRIVATE ${console_bridge_INCLUDE_DIRS})
