cmake_minimum_required(VERSION 3.16)
project(primer VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
option(PRIMER_BUILD_TESTS "Build the Catch2 tests" ON)
option(PRIMER_BUILD_EXAMPLES "Build the examples" ON)
option(PRIMER_BUILD_BENCH "Build the Google Benchmark suite" OFF)
option(PRIMER_WERROR "Treat warnings of primer's own targets as errors" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)

# The library: headers only.
add_library(primer INTERFACE)
add_library(primer::primer ALIAS primer)
target_include_directories(primer INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(primer INTERFACE cxx_std_17)
target_link_libraries(primer INTERFACE Eigen3::Eigen urdfdom::urdfdom_model)
target_compile_definitions(primer INTERFACE
  $<BUILD_INTERFACE:PRIMER_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models">
  $<INSTALL_INTERFACE:PRIMER_MODEL_DIR="$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/primer/models">)

# The same headers, compiled (docs/architecture.md, "Two ways to link"): a program that links
# primer::compiled parses the declarations only, and libprimer_compiled defines the functions that
# are not templates once. Link primer::primer or primer::compiled, never both.
add_library(primer_compiled STATIC src/primer.cpp)
add_library(primer::compiled ALIAS primer_compiled)
set_target_properties(primer_compiled PROPERTIES EXPORT_NAME compiled POSITION_INDEPENDENT_CODE ON)
target_link_libraries(primer_compiled PUBLIC primer)
target_compile_definitions(primer_compiled INTERFACE PRIMER_COMPILED)

# The optional DART component (include/primer/dart/): DART as an independent plant with real
# contact. On by default when DART 6.12 with its URDF loader is found.
find_package(DART 6.12 QUIET COMPONENTS utils-urdf)
include(CMakeDependentOption)
cmake_dependent_option(PRIMER_WITH_DART "Build the DART plant's target, tests and examples" ON "DART_FOUND" OFF)
if(PRIMER_WITH_DART)
  add_library(primer_dart INTERFACE)
  add_library(primer::dart ALIAS primer_dart)
  set_target_properties(primer_dart PROPERTIES EXPORT_NAME dart)
  target_link_libraries(primer_dart INTERFACE primer dart dart-utils-urdf)
endif()

# The optional gait design component (include/primer/design/): NLopt for the search, yaml-cpp
# for problem files, and the primer_design_gait command. On by default when both are found.
find_package(NLopt CONFIG QUIET)
find_package(yaml-cpp CONFIG QUIET)
if(NLopt_FOUND AND yaml-cpp_FOUND)
  set(PRIMER_DESIGN_DEPENDENCIES_FOUND ON)
endif()
cmake_dependent_option(PRIMER_WITH_DESIGN "Build the gait design target, its command and tests" ON
  "PRIMER_DESIGN_DEPENDENCIES_FOUND" OFF)
if(PRIMER_WITH_DESIGN)
  add_library(primer_design INTERFACE)
  add_library(primer::design ALIAS primer_design)
  set_target_properties(primer_design PROPERTIES EXPORT_NAME design)
  target_link_libraries(primer_design INTERFACE primer NLopt::nlopt yaml-cpp)
endif()

# Warning flags for primer's own executables (tests, examples, benchmarks).
add_library(primer_warnings INTERFACE)
target_compile_options(primer_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${PRIMER_WERROR}>:-Werror>)
target_link_libraries(primer_compiled PRIVATE $<BUILD_INTERFACE:primer_warnings>)

install(TARGETS primer primer_compiled EXPORT primerTargets)
if(PRIMER_WITH_DART)
  install(TARGETS primer_dart EXPORT primerTargets)
endif()
if(PRIMER_WITH_DESIGN)
  install(TARGETS primer_design EXPORT primerTargets)
  # primer_design_gait PROBLEM.yaml [--out DIR]: a gait from a URDF and a problem file.
  add_executable(primer_design_gait tools/design_gait.cpp)
  target_link_libraries(primer_design_gait PRIVATE primer::design primer_warnings)
  install(TARGETS primer_design_gait)
endif()
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/primer/models)
install(EXPORT primerTargets NAMESPACE primer:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primer)
include(CMakePackageConfigHelpers)
set(PRIMER_CONFIG_WITH_DART ${PRIMER_WITH_DART})
set(PRIMER_CONFIG_WITH_DESIGN ${PRIMER_WITH_DESIGN})
configure_package_config_file(cmake/primerConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/primerConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primer)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/primerConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/primerConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/primerConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/primer)

# The optional Python module (python/): pybind11 bindings with NumPy arrays. On by default when
# pybind11 and a Python with NumPy are found. Debian's python3-numpy and pybind11-dev serve
# Debian's /usr/bin/python3, so that interpreter is preferred over others on the PATH (pyenv, venvs)
# unless Python_EXECUTABLE is given.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.7 QUIET COMPONENTS Interpreter Development.Module NumPy)
if(Python_FOUND AND Python_NumPy_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
cmake_dependent_option(PRIMER_WITH_PYTHON "Build the Python module (pybind11), its tests and examples" ON
  "pybind11_FOUND" OFF)
if(PRIMER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PRIMER_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(PRIMER_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(PRIMER_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# libFuzzer targets for the URDF and gait loaders (clang only; tools/fuzz.sh builds and runs them).
option(PRIMER_BUILD_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++)" OFF)
if(PRIMER_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
