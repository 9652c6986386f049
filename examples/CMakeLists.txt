# Example executables; each writes CSV and PNG files into its working directory's out/ folder.
# They link primer::compiled, the way the README recommends; the tests use the headers alone
# (docs/architecture.md, "Two ways to link").

# model_tour [OUT_DIR]: the three shipped models and a passive fall of the three-link biped.
add_executable(model_tour model_tour.cpp)
target_link_libraries(model_tour PRIVATE primer::compiled primer_warnings)
if(PRIMER_BUILD_TESTS)
  add_test(NAME example_model_tour COMMAND model_tour ${CMAKE_CURRENT_BINARY_DIR}/out)
endif()
# vlip_primer [OUT_DIR]: the paper's simulation, unprimed and primed (the main demo).
add_executable(vlip_primer vlip_primer.cpp)
target_link_libraries(vlip_primer PRIVATE primer::compiled primer_warnings)

# harpy_template_walk: the Harpy-class biped through the VLIP template, the numbers of docs/harpy.md.
add_executable(harpy_template_walk harpy_template_walk.cpp)
target_link_libraries(harpy_template_walk PRIVATE primer::compiled primer_warnings)
if(PRIMER_BUILD_TESTS)
  add_test(NAME example_harpy_template_walk COMMAND harpy_template_walk)
endif()

# three_link_walk / five_link_walk [OUT_DIR]: 20 steps on the shipped HZD gaits, CSV + PNG.
foreach(ex three_link_walk five_link_walk)
  add_executable(${ex} ${ex}.cpp)
  target_link_libraries(${ex} PRIVATE primer::compiled primer_warnings)
  if(PRIMER_BUILD_TESTS)
    add_test(NAME example_${ex} COMMAND ${ex} ${CMAKE_CURRENT_BINARY_DIR}/out)
  endif()
endforeach()

# primer_campaign: the robustness campaign (tools/campaign.cpp, docs/robustness.md); its NMPC
# comparators need NLopt.
find_library(PRIMER_NLOPT_LIBRARY nlopt)
find_path(PRIMER_NLOPT_INCLUDE nlopt.hpp)
if(PRIMER_NLOPT_LIBRARY AND PRIMER_NLOPT_INCLUDE)
  find_package(Threads REQUIRED)
  add_executable(primer_campaign ${PROJECT_SOURCE_DIR}/tools/campaign.cpp)
  target_include_directories(primer_campaign PRIVATE ${PRIMER_NLOPT_INCLUDE})
  target_link_libraries(primer_campaign PRIVATE primer::compiled primer_warnings ${PRIMER_NLOPT_LIBRARY} Threads::Threads)
  if(PRIMER_WITH_DART)  # --plant dart
    target_link_libraries(primer_campaign PRIVATE primer::dart)
    target_compile_definitions(primer_campaign PRIVATE PRIMER_WITH_DART)
  endif()
  install(TARGETS primer_campaign)
  if(PRIMER_BUILD_TESTS)
    # The quick family (20 cases per model, docs/robustness.md) against issue 16's targets, all of
    # them on both models (the full VLIP family misses primed_better, docs/robustness.md).
    add_test(NAME campaign_quick_vlip COMMAND primer_campaign --quick --model vlip --targets
             --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_quick_vlip.jsonl)
    add_test(NAME campaign_quick_five_link COMMAND primer_campaign --quick --model five_link --targets
             --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_quick_five_link.jsonl)
    # The quick family in DART, in the direction of issue 37's targets (docs/dart.md), which are the
    # family's without faults while walking (their own results: docs/robustness.md).
    if(PRIMER_WITH_DART)
      add_test(NAME campaign_quick_five_link_dart COMMAND primer_campaign --quick --model five_link --plant dart
               --fault-probability 0 --methods unprimed,primed,rg --require primed_faults<=0 --require primed_falls<=unprimed_falls
               --require falls_mu_above_0.3<=0 --require primed_slide_p90_mm<=5
               --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_quick_five_link_dart.jsonl)
      # The VLIP's primed walk falls more often than its unprimed one in DART over the full family
      # (docs/dart.md: that target is missed), so its quick family asserts no such order.
      add_test(NAME campaign_quick_vlip_dart COMMAND primer_campaign --quick --model vlip --plant dart
               --fault-probability 0 --methods unprimed,primed,rg --require primed_faults<=0
               --require primed_slide_p90_mm<=5
               --out ${CMAKE_CURRENT_BINARY_DIR}/campaign_quick_vlip_dart.jsonl)
      set_tests_properties(campaign_quick_five_link_dart campaign_quick_vlip_dart PROPERTIES TIMEOUT 300)
    endif()
    set_tests_properties(campaign_quick_vlip campaign_quick_five_link PROPERTIES TIMEOUT 300)
  endif()
else()
  message(STATUS "NLopt not found: primer_campaign is not built")
endif()

# five_link_primer [OUT_DIR]: the primer on the five-link biped (five_link_scenario.hpp), unprimed
# and primed on a low-friction patch under a knee-flexion bound; CSV + PNG and a summary line.
add_executable(five_link_primer five_link_primer.cpp)
target_link_libraries(five_link_primer PRIVATE primer::compiled primer_warnings)

# five_link_kicks [OUT_DIR]: the primed five-link biped kicked toward its knee bound, with and
# without the output transient in the prediction; CSV + PNG and a summary line.
add_executable(five_link_kicks five_link_kicks.cpp)
target_link_libraries(five_link_kicks PRIVATE primer::compiled primer_warnings)

# dart_five_link_primer [DART's flags] [--mu-preview] [OUT_DIR]: the five-link scenario with DART
# as the plant (real contact: slips and falls); CSV + PNG and a summary line. dart_vlip_primer
# [DART's flags] [OUT_DIR]: the paper's VLIP scenario on two light legs in DART; CSV and a summary line.
if(PRIMER_WITH_DART)
  add_executable(dart_five_link_primer dart_five_link_primer.cpp)
  target_link_libraries(dart_five_link_primer PRIVATE primer::dart primer::compiled primer_warnings)
  add_executable(dart_vlip_primer dart_vlip_primer.cpp)
  target_link_libraries(dart_vlip_primer PRIVATE primer::dart primer::compiled primer_warnings)
  # dart_harpy_walk [DART's flags] [--family]: the Harpy-class biped through the VLIP template in DART.
  add_executable(dart_harpy_walk dart_harpy_walk.cpp)
  target_link_libraries(dart_harpy_walk PRIVATE primer::dart primer::compiled primer_warnings)
  install(TARGETS dart_five_link_primer dart_vlip_primer dart_harpy_walk)
  if(PRIMER_BUILD_TESTS)
    add_test(NAME example_dart_five_link_primer COMMAND dart_five_link_primer ${CMAKE_CURRENT_BINARY_DIR}/out)
    set_tests_properties(example_dart_five_link_primer PROPERTIES
      PASS_REGULAR_EXPRESSION "dart_five_link_primer: unprimed_slip_mm=[0-9.]+ primed_slip_mm=")
    add_test(NAME example_dart_vlip_primer COMMAND dart_vlip_primer ${CMAKE_CURRENT_BINARY_DIR}/out)
    set_tests_properties(example_dart_vlip_primer PROPERTIES
      PASS_REGULAR_EXPRESSION "dart_vlip_primer: unprimed_slip_mm=[0-9.]+ primed_slip_mm=[0-9.]+ unprimed_falls=[01] primed_falls=0")
    add_test(NAME example_dart_harpy_walk COMMAND dart_harpy_walk ${CMAKE_CURRENT_BINARY_DIR}/out)
    set_tests_properties(example_dart_harpy_walk PROPERTIES
      PASS_REGULAR_EXPRESSION "dart_harpy_walk: falls=0 steps=[0-9]+ slide_mm=[0-9.]+ max_friction_ratio=[0-9.]+ patch_0.3_falls=0 ")
    add_test(NAME example_dart_harpy_bad_flag COMMAND dart_harpy_walk --detector ode)
    set_tests_properties(example_dart_harpy_bad_flag PROPERTIES WILL_FAIL TRUE TIMEOUT 5)
    add_test(NAME example_dart_bad_solver COMMAND dart_five_link_primer --solver lemke)
    set_tests_properties(example_dart_bad_solver PROPERTIES WILL_FAIL TRUE TIMEOUT 5)
  endif()
endif()

if(PRIMER_BUILD_TESTS)
  add_test(NAME example_five_link_kicks COMMAND five_link_kicks ${CMAKE_CURRENT_BINARY_DIR}/out)
  set_tests_properties(example_five_link_kicks PROPERTIES PASS_REGULAR_EXPRESSION "five_link_kicks: cases=63 ")
  # The two primer scenarios end to end (CSV, plots, summary line), and the command line every
  # example shares: --help, and an output folder that cannot be written (one line, exit 2, before
  # any work: the time-out would catch a run that simulated first).
  foreach(ex vlip_primer five_link_primer)
    add_test(NAME example_${ex} COMMAND ${ex} ${CMAKE_CURRENT_BINARY_DIR}/out)
    set_tests_properties(example_${ex} PROPERTIES PASS_REGULAR_EXPRESSION "${ex}: unprimed_violation_fraction=")
  endforeach()
  add_test(NAME example_help COMMAND vlip_primer --help)
  set_tests_properties(example_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: vlip_primer \\[--help\\] \\[--animate\\[=gif\\|mp4\\|html\\]\\] \\[OUT_DIR\\]")
  add_test(NAME example_unwritable_folder COMMAND five_link_primer /dev/null/out)
  set_tests_properties(example_unwritable_folder PROPERTIES WILL_FAIL TRUE TIMEOUT 5)
  add_test(NAME example_unknown_option COMMAND three_link_walk --frobnicate)
  set_tests_properties(example_unknown_option PROPERTIES WILL_FAIL TRUE TIMEOUT 5)
endif()
