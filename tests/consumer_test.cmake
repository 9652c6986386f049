# ctest script (cmake -P): installs primer from the current build into a temporary prefix inside
# the build directory, then configures, builds and runs tests/consumer against that prefix only.
# Fails if the installed package, its exported target or its installed models are broken.
#
# Variables: PRIMER_BUILD (build dir to install), WORK (scratch dir), CONSUMER_SRC,
# CXX (compiler), CXX_FLAGS, BUILD_TYPE.
foreach(v PRIMER_BUILD WORK CONSUMER_SRC)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "consumer_test.cmake: -D${v}=... is required")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

set(prefix "${WORK}/prefix")
set(build "${WORK}/build")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("---- ${what}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer test: ${what} failed (${rc})")
  endif()
endfunction()

run("install primer to ${prefix}" "${CMAKE_COMMAND}" --install "${PRIMER_BUILD}" --prefix "${prefix}")
# The README's controller example, extracted verbatim, is built and run too.
set(readme_example "")
if(DEFINED README)
  file(READ "${README}" readme)
  string(REGEX MATCH "```cpp\n(#include <iostream>\n#include <primer/[^`]*)```" found_example "${readme}")
  if(NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "consumer test: no controller example (```cpp #include <iostream> #include <primer/...> ...) in ${README}")
  endif()
  set(readme_example "${WORK}/readme_example.cpp")
  file(WRITE "${readme_example}" "${CMAKE_MATCH_1}")
endif()

run("configure consumer"
  "${CMAKE_COMMAND}" -S "${CONSUMER_SRC}" -B "${build}"
  "-DREADME_EXAMPLE=${readme_example}"
  "-DCMAKE_PREFIX_PATH=${prefix}"
  "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
  "-DCMAKE_CXX_COMPILER=${CXX}"
  "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
  -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)

# The package must have been found in the fresh prefix, not anywhere else.
file(STRINGS "${build}/CMakeCache.txt" dir_line REGEX "^primer_DIR:")
string(REGEX REPLACE "^primer_DIR:[A-Z]+=" "" found "${dir_line}")
get_filename_component(real_prefix "${prefix}" REALPATH)
get_filename_component(real_found "${found}" REALPATH)
string(FIND "${real_found}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "consumer test: primer was found in '${found}', not under '${prefix}'")
endif()

run("build consumer" "${CMAKE_COMMAND}" --build "${build}")
run("run consumer" "${build}/consumer" "${real_prefix}")
if(readme_example)
  run("run the README example" "${build}/readme_example")
endif()

# The installed Python package (when primer was built with it): imported from the prefix alone,
# with its own copy of the models.
if(DEFINED PYTHON)
  file(GLOB_RECURSE init "${prefix}/*.py")
  list(FILTER init INCLUDE REGEX "/primer/__init__\\.py$")
  if(NOT init)
    message(FATAL_ERROR "consumer test: the Python package primer was not installed under ${prefix}")
  endif()
  get_filename_component(package "${init}" DIRECTORY)
  get_filename_component(site "${package}" DIRECTORY)
  # (in a file: run() passes its arguments as a list, which would split the code at each ';')
  file(WRITE "${WORK}/import_primer.py" [=[
import sys
import primer
assert primer.__file__.startswith(sys.argv[1]), primer.__file__
m = primer.five_link_biped()
assert m.source.startswith(sys.argv[1]), m.source
walk = primer.FiveLinkScenario().run()
assert walk.summary.steps > 5, walk.summary.steps
print(m, walk.summary.steps, "steps")
]=])
  run("import the installed Python package"
    "${CMAKE_COMMAND}" -E env --unset=PRIMER_MODEL_DIR "PYTHONPATH=${site}" "${PYTHON}" "${WORK}/import_primer.py" "${package}")
endif()
