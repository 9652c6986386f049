# primer_bench: Google Benchmark suite (docs/benchmarks.md; tools/bench.sh builds and runs it).
# Baselines in the same binary: KDL dynamics (tests/kdl_from_urdf.hpp), the scalar reference
# governor (include/primer/compare/scalar_reference_governor.hpp) and NLopt-based per-tick
# filters (compare/optim_filters.hpp, bench-only).
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
find_library(PRIMER_BENCH_NLOPT_LIBRARY nlopt REQUIRED)
find_path(PRIMER_BENCH_NLOPT_INCLUDE nlopt.hpp REQUIRED)

add_executable(primer_bench bench_main.cpp bench_dynamics.cpp bench_tick.cpp bench_comparators.cpp)
target_include_directories(primer_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests
                                                ${PROJECT_SOURCE_DIR}/examples)
target_include_directories(primer_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${PRIMER_BENCH_NLOPT_INCLUDE})
target_link_libraries(primer_bench PRIVATE primer::primer primer_warnings benchmark::benchmark
                                           ${orocos_kdl_LIBRARIES} ${PRIMER_BENCH_NLOPT_LIBRARY})

# Instruction counts under callgrind (tools/bench.sh --instructions): BM_TickTabulated's replayed
# ticks and BM_ClosedLoopTabulated's run, without Google Benchmark's adaptive iteration counts.
add_executable(primer_instructions instructions.cpp)
target_include_directories(primer_instructions PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(primer_instructions PRIVATE primer::primer primer_warnings)
# The same program with the tick from libprimer_compiled, as the examples link it.
add_executable(primer_instructions_compiled instructions.cpp)
target_include_directories(primer_instructions_compiled PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(primer_instructions_compiled PRIVATE primer::compiled primer_warnings)

# With the tests on, a smoke run of the micro-benchmarks (a few iterations each, the comparators'
# included; the slow scenario, closed-loop and example benchmarks excluded), so that a benchmark
# that errors or crashes fails ctest in a bench-enabled build. Timings come from tools/bench.sh,
# not from this.
if(PRIMER_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND primer_bench "--benchmark_filter=-Scenario_|ClosedLoop|Example"
                                    --benchmark_min_time=0.001)
  # Google Benchmark exits 0 after SkipWithError; its console line says "ERROR OCCURRED".
  set_tests_properties(bench_smoke PROPERTIES FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
  foreach(model vlip three_link five_link)
    add_test(NAME instructions_tick_${model} COMMAND primer_instructions tick ${model} 1)
  endforeach()
  add_test(NAME instructions_closed_loop_five_link COMMAND primer_instructions closed-loop five_link)
endif()
