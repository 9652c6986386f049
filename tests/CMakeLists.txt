find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(primer_catch_main STATIC catch_main.cpp)
target_link_libraries(primer_catch_main PUBLIC Catch2::Catch2)

# primer_add_test(name sources... [LIBS libs...])
function(primer_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE primer::primer primer_catch_main primer_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE PRIMER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  # --warn NoTests: a ctest whose name matches no case fails (catch_discover_tests splits a case's
  # name at ';', and Catch2 passes a filter that matches nothing).
  catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS --warn NoTests)
endfunction()

# The layers include only downward (docs/architecture.md): cmake/check_layers.cmake.
add_test(NAME include_layers COMMAND ${CMAKE_COMMAND} -DPRIMER_INCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                                     -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

# Header-only and compiled linkage (docs/architecture.md, "Two ways to link"): cmake/check_linkage.cmake.
add_library(primer_header_only_symbols OBJECT header_only_symbols.cpp)
target_link_libraries(primer_header_only_symbols PRIVATE primer::primer primer_warnings)
add_test(NAME linkage COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM}
                              "-DHEADER_ONLY_OBJECT=$<TARGET_OBJECTS:primer_header_only_symbols>"
                              -DLIBRARY=$<TARGET_FILE:primer_compiled>
                              -P ${PROJECT_SOURCE_DIR}/cmake/check_linkage.cmake)

primer_add_test(test_model test_model.cpp)
primer_add_test(test_hzd test_hzd.cpp)

# URDF bad-input and user-model tests (data files in tests/data/).
primer_add_test(test_urdf_errors test_urdf_errors.cpp)
primer_add_test(test_urdf_import test_urdf_import.cpp)

# Export test: install this build to a scratch prefix and build tests/consumer against it.
add_test(NAME consumer_export
  COMMAND ${CMAKE_COMMAND}
    -DPRIMER_BUILD=${CMAKE_BINARY_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_export
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DREADME=${PROJECT_SOURCE_DIR}/README.md
    -DCXX=${CMAKE_CXX_COMPILER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    -DBUILD_TYPE=$<CONFIG>
    $<$<BOOL:${PRIMER_WITH_PYTHON}>:-DPYTHON=${Python_EXECUTABLE}>
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer_export PROPERTIES TIMEOUT 600)

# Physics tests of the model layer, and the comparison with KDL (an independent implementation).
primer_add_test(test_dynamics test_dynamics.cpp)
# Closed-chain legs, the point-foot stance and vectored thrusters (data: tests/data/rod_biped.urdf);
# the template embedding of the Harpy-class biped and the task-space law on it (test_embedding).
primer_add_test(test_loops test_loops.cpp test_embedding.cpp)
# The public Harpy URDF as published, when given (it is not copied here: docs/models.md).
set(PRIMER_HARPY_PUBLIC_URDF "" CACHE FILEPATH "the public Harpy URDF (sesteban951/harpy, models/urdf/harpy.urdf), for test_public_harpy")
if(PRIMER_HARPY_PUBLIC_URDF)
  if(NOT EXISTS "${PRIMER_HARPY_PUBLIC_URDF}")
    message(FATAL_ERROR "PRIMER_HARPY_PUBLIC_URDF: no file ${PRIMER_HARPY_PUBLIC_URDF}")
  endif()
  primer_add_test(test_public_harpy test_public_harpy.cpp)
  target_compile_definitions(test_public_harpy PRIVATE PRIMER_HARPY_PUBLIC_URDF="${PRIMER_HARPY_PUBLIC_URDF}")
endif()
find_package(orocos_kdl REQUIRED)
primer_add_test(test_kdl test_kdl.cpp LIBS ${orocos_kdl_LIBRARIES})
target_include_directories(test_kdl SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# The dynamics, the impact and the friction against DART, and the DART plant in closed loop.
if(PRIMER_WITH_DART)
  primer_add_test(test_dart test_dart.cpp LIBS primer::dart)
  primer_add_test(test_dart_vlip test_dart_vlip.cpp LIBS primer::dart)  # the VLIP with two light legs
  primer_add_test(test_dart_loops test_dart_loops.cpp LIBS primer::dart)  # closed chains, point foot
  # The DART plant's URDF loading: hostile geometry, meshes and paths are ModelErrors, never an abort.
  primer_add_test(test_dart_urdf test_dart_urdf.cpp LIBS primer::dart)
endif()

# HZD walking of the planar bipeds: hybrid simulator, gait files (data in tests/data/gait_*.txt),
# impact invariants, transversality and Section 3 deformations, Poincaré maps, 50-step walks.
primer_add_test(test_hybrid_sim test_hybrid_sim.cpp)
primer_add_test(test_gait test_gait.cpp)
primer_add_test(test_walking test_walking.cpp)
# Gait design (include/primer/design/): problem files, relabelling with negated coordinates, and the
# designed gaits of models/*_design.yaml checked in the full-order closed loop; the command.
if(PRIMER_WITH_DESIGN)
  primer_add_test(test_gait_design test_gait_design.cpp LIBS primer::design)
  add_test(NAME design_gait_compass COMMAND primer_design_gait ${PROJECT_SOURCE_DIR}/models/compass_design.yaml
           --out ${CMAKE_CURRENT_BINARY_DIR}/design_gait_out)
  set_tests_properties(design_gait_compass PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*compass_design_gait.txt")
  add_test(NAME design_gait_help COMMAND primer_design_gait --help)
  set_tests_properties(design_gait_help PROPERTIES PASS_REGULAR_EXPRESSION "relabel:.*bounds:.*step_length")
  add_test(NAME design_gait_bad_key COMMAND primer_design_gait ${CMAKE_CURRENT_SOURCE_DIR}/data/design_bad_key.yaml)
  set_tests_properties(design_gait_bad_key PROPERTIES
    PASS_REGULAR_EXPRESSION "design_bad_key.yaml:4: bounds: unknown key 'frictoin'")
  # A relabelling that does not put the robot where it was (the compass's hip not negated) is refused
  # before the search, naming the problem file, the model and the fix.
  add_test(NAME design_gait_bad_relabel COMMAND primer_design_gait ${CMAKE_CURRENT_SOURCE_DIR}/data/design_bad_relabel.yaml
           --out ${CMAKE_CURRENT_BINARY_DIR}/design_gait_bad_relabel_out)
  set_tests_properties(design_gait_bad_relabel PROPERTIES
    PASS_REGULAR_EXPRESSION "design_bad_relabel.yaml: .*compass_biped.urdf: relabelling \\(swap \\[\\], negate \\[\\], swing foot right_leg\\) is wrong: .*'hip' negated as well"
    FAIL_REGULAR_EXPRESSION "round 1:")
  # An --out that cannot be created fails before the search (a folder under a file cannot be made, even by root).
  add_test(NAME design_gait_bad_out COMMAND primer_design_gait ${PROJECT_SOURCE_DIR}/models/compass_design.yaml
           --out ${CMAKE_CURRENT_SOURCE_DIR}/data/design_bad_key.yaml/out)
  set_tests_properties(design_gait_bad_out PROPERTIES
    PASS_REGULAR_EXPRESSION "--out .*design_bad_key.yaml/out: cannot create the folder"
    FAIL_REGULAR_EXPRESSION "round 1:")
endif()

# The primer layer: deformation, constraints, governor, thruster window, the paper's VLIP scenario.
primer_add_test(test_primer test_primer.cpp)


# Tabulated zero dynamics against the exact restriction dynamics and prediction (controllers and
# states from controller_setups.hpp).
primer_add_test(test_zero_dynamics_table test_zero_dynamics_table.cpp)

# The control tick does not allocate (EIGEN_RUNTIME_NO_MALLOC plus an operator-new counter, asserts
# active in every build type); controllers and states from controller_setups.hpp.
primer_add_test(test_no_malloc test_no_malloc.cpp)
target_compile_options(test_no_malloc PRIVATE -UNDEBUG)

# The primer on the five-link biped: the five_link_primer scenario (include/primer/sim/five_link_scenario.hpp),
# feasible target, return to zero, and the thruster window's hybrid invariance.
primer_add_test(test_five_link_primer test_five_link_primer.cpp)
# The controller builder: options to controller, the impact velocity ratio against the impact map.
primer_add_test(test_controller_builder test_controller_builder.cpp)
primer_add_test(test_impact_friction test_impact_friction.cpp)
primer_add_test(test_step_bounds test_step_bounds.cpp)
primer_add_test(test_touchdown_bound test_touchdown_bound.cpp)


# The world-coordinates fast path of the control tick (model/world_dynamics.hpp) against the
# body-frame reference algorithms, and stance/restriction dynamics against their definitions.
primer_add_test(test_world_dynamics test_world_dynamics.cpp)

# Reliability (docs/reliability.md): numerical faults (NaN/Inf, singular decoupling, lost
# transversality, infeasible stack, divergence); physics properties over 10^4 seeded random states
# per model (fewer under a sanitizer, where each sample is ~10x slower); thread safety (two
# controllers on two threads sharing one Model; tools/test.sh --tsan runs it under ThreadSanitizer).
primer_add_test(test_faults test_faults.cpp)
# Faults while walking (sim/fault.hpp, sim/control_loop.hpp): injected into the walk, walked through.
primer_add_test(test_fault_injection test_fault_injection.cpp)
primer_add_test(test_properties test_properties.cpp)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  target_compile_definitions(test_properties PRIVATE PRIMER_PROPERTY_SAMPLES=2000)
endif()
find_package(Threads REQUIRED)
primer_add_test(test_threads test_threads.cpp LIBS Threads::Threads)
# Under ASan (tools/test.sh --sanitize): the sanitizer still reports an overflow of an Eigen
# matrix's storage, and, with DART linked, the Eigen allocator matches Debian's unsanitized DART
# (tests/sanitizer_check.cpp). Its exit status is ignored: it passes only on ASan's report.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  add_executable(sanitizer_check sanitizer_check.cpp)
  target_link_libraries(sanitizer_check PRIVATE Eigen3::Eigen primer_warnings)
  set(expected "ERROR: AddressSanitizer: heap-buffer-overflow.*WRITE of size 8.*sanitizer_check.cpp")
  if(PRIMER_WITH_DART)
    set(expected "malloc_already_aligned=1 align=16 misaligned=0.*${expected}")
  endif()
  add_test(NAME sanitizer_check COMMAND sanitizer_check)
  set_tests_properties(sanitizer_check PROPERTIES PASS_REGULAR_EXPRESSION "${expected}" TIMEOUT 60)
endif()

# The scalar reference governor (the benchmarks' comparator, compare/scalar_reference_governor.hpp).
primer_add_test(test_scalar_rg test_scalar_rg.cpp)

# Loader robustness: what urdfdom rejects is named by primer, fuzz regressions, and a replay of the
# committed fuzz seeds (fuzz/corpus/) through both loaders in every build, sanitizers included.
primer_add_test(test_loader_robustness test_loader_robustness.cpp)
target_compile_definitions(test_loader_robustness PRIVATE PRIMER_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus")
# The control tick's fuzz corpus (fuzz/corpus/tick_*/) replayed through the fuzz targets' own
# harness (fuzz/tick_harness.cpp), without libFuzzer, in every build.
primer_add_test(test_tick_corpus test_tick_corpus.cpp ${PROJECT_SOURCE_DIR}/fuzz/tick_harness.cpp)
target_include_directories(test_tick_corpus PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
target_compile_definitions(test_tick_corpus PRIVATE PRIMER_FUZZ_CORPUS="${PROJECT_SOURCE_DIR}/fuzz/corpus")

# The primer under real limits: input bounds and saturation, the circular friction cone, the control
# tick's contract, contact checks, and the governor's parts (output transient, taper, rate, repulsion).
primer_add_test(test_limits test_limits.cpp)

# The plant's departures from the controller (inertial error, sensor, push) and the campaign's
# families and parameter rule; the quick campaign itself is the ctest campaign_quick
# (examples/CMakeLists.txt).
primer_add_test(test_plant test_plant.cpp)
primer_add_test(test_campaign test_campaign.cpp)
