# The Python package `primer`: the pybind11 extension primer._primer and the pure-Python
# primer/__init__.py, assembled in <build>/python/primer (the build tree's package, which the tests
# and examples import) and installed into Python's site-packages (PRIMER_PYTHON_INSTALL_DIR).
pybind11_add_module(primer_python MODULE NO_EXTRAS  # NO_EXTRAS: no LTO, whose serial link doubles the build
  src/module.cpp src/bind_model.cpp src/bind_hzd.cpp src/bind_governor.cpp src/bind_sim.cpp
  src/bind_template.cpp)
target_link_libraries(primer_python PRIVATE primer primer_warnings)
if(PRIMER_WITH_DESIGN)  # primer.design_gait and friends (src/bind_design.cpp)
  target_sources(primer_python PRIVATE src/bind_design.cpp)
  target_link_libraries(primer_python PRIVATE primer_design)
  target_compile_definitions(primer_python PRIVATE PRIMER_PYTHON_WITH_DESIGN)
endif()
if(TARGET NLopt::nlopt)  # run_case's NMPCs and QP filter (include/primer/sim/campaign_methods.hpp)
  target_link_libraries(primer_python PRIVATE NLopt::nlopt)
  target_compile_definitions(primer_python PRIVATE PRIMER_PYTHON_WITH_NLOPT)
endif()
if(PRIMER_WITH_DART)  # primer.dart_walk (src/bind_dart.cpp)
  target_sources(primer_python PRIVATE src/bind_dart.cpp)
  target_link_libraries(primer_python PRIVATE primer::dart)
  target_compile_definitions(primer_python PRIVATE PRIMER_PYTHON_WITH_DART)
endif()
set(PRIMER_PYTHON_PACKAGE ${CMAKE_CURRENT_BINARY_DIR}/primer)
set_target_properties(primer_python PROPERTIES OUTPUT_NAME _primer
  LIBRARY_OUTPUT_DIRECTORY ${PRIMER_PYTHON_PACKAGE})
# The package carries its own copy of the shipped models, so it works wherever it is installed.
add_custom_command(TARGET primer_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/primer/__init__.py ${PRIMER_PYTHON_PACKAGE}/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/models ${PRIMER_PYTHON_PACKAGE}/models
  VERBATIM)

# Relative to the install prefix: the interpreter's platlib under its own prefix (Debian's
# /usr/local/lib/python3.X/dist-packages becomes lib/python3.X/dist-packages).
if(NOT PRIMER_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -c
    "import os, sysconfig; p = os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_config_var('platbase')); print(p[6:] if p.startswith('local/') else p)"
    OUTPUT_VARIABLE PRIMER_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS primer_python LIBRARY DESTINATION ${PRIMER_PYTHON_INSTALL_DIR}/primer)
install(FILES primer/__init__.py DESTINATION ${PRIMER_PYTHON_INSTALL_DIR}/primer)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${PRIMER_PYTHON_INSTALL_DIR}/primer/models)

if(PRIMER_BUILD_TESTS)
  # The C++ side of the bindings' agreement test: the same quantities from the C++ library.
  add_executable(python_reference tests/python_reference.cpp)
  target_link_libraries(python_reference PRIVATE primer primer_warnings)
  set(env "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" "PRIMER_PYTHON_REFERENCE=$<TARGET_FILE:python_reference>"
          "MPLBACKEND=Agg")
  if(PRIMER_WITH_DESIGN)  # test_design.py compares with the command's gait file
    list(APPEND env "PRIMER_DESIGN_GAIT=$<TARGET_FILE:primer_design_gait>")
  endif()
  if(PRIMER_BUILD_EXAMPLES)  # the tests compare with the examples' summary lines
    list(APPEND env "PRIMER_EXAMPLES_DIR=${PROJECT_BINARY_DIR}/examples")
  endif()
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tests PROPERTIES ENVIRONMENT "${env}" LABELS python)
  set(examples five_link_patch inspect_urdf draw_robot)
  if(PRIMER_WITH_DESIGN)
    list(APPEND examples design_gait)
  endif()
  if(PRIMER_WITH_DART)
    list(APPEND examples dart_patch)
  endif()
  if(PRIMER_WITH_DESIGN)
    # docs/your_robot.md, run as written: the Winter walker's gait designed by the command, then
    # walked onto the low-friction patch from Python, unprimed and primed.
    set(your_robot ${PROJECT_BINARY_DIR}/out/your_robot)
    add_test(NAME your_robot_design COMMAND primer_design_gait ${PROJECT_SOURCE_DIR}/examples/your_robot/winter_walker.yaml
             --out ${your_robot})
    set_tests_properties(your_robot_design PROPERTIES FIXTURES_SETUP your_robot_gait
      PASS_REGULAR_EXPRESSION "wrote .*winter_walker_gait.txt")
    add_test(NAME your_robot_walk COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/your_robot/walk_patch.py
             ${your_robot}/winter_walker_gait.txt --out ${your_robot})
    set_tests_properties(your_robot_walk PROPERTIES FIXTURES_REQUIRED your_robot_gait ENVIRONMENT "${env}" LABELS python
      PASS_REGULAR_EXPRESSION "primed_violation_fraction=0.0000 unprimed_falls=[1-9][0-9]* primed_falls=0")
    if(PRIMER_WITH_DART)  # the walks in DART on a μ 0.2 patch (docs/your_robot.md, "In DART")
      add_test(NAME your_robot_walk_dart COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/your_robot/walk_patch.py
               ${your_robot}/winter_walker_gait.txt --dart --mu-patch 0.2 --out ${your_robot}/dart)
      set_tests_properties(your_robot_walk_dart PROPERTIES FIXTURES_REQUIRED your_robot_gait ENVIRONMENT "${env}"
        LABELS python PASS_REGULAR_EXPRESSION "your_robot_dart: .*primed_fall='none' primed_slides_less=yes")
    endif()
  endif()
  foreach(example ${examples})
    add_test(NAME python_example_${example}
      COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/${example}.py --out ${PROJECT_BINARY_DIR}/out/python)
    set_tests_properties(python_example_${example} PROPERTIES ENVIRONMENT "${env}" LABELS python)
  endforeach()
endif()
