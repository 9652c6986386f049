# shellcheck shell=bash
# Shared set-up for tools/test.sh and tools/demo.sh (sourced, not run).
# Installs the Debian packages primer needs when some are missing; a machine that already has
# them does not call apt at all. Defines PRIMER_ROOT (the repository) and primer_configure_build.

PRIMER_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PRIMER_ROOT

# Build tools, the library's dependencies (Eigen, urdfdom), the test framework (Catch2 v2), the
# independent reference dynamics used in tests (KDL), plotting for the demos, the benchmark
# library, NLopt (gait design and the optimization-based comparators), yaml-cpp (gait design
# problem files, include/primer/design/) and DART (the independent
# plant with real contact, include/primer/dart/; dart/dart.hpp needs ikfast, which libdart-dev
# does not pull in), the Python module with its tests and plots (python/), ffmpeg (the examples'
# --animate=mp4), three.js (libjs-three: the 3D viewer of --animate=html and primer.write_viewer
# inlines it into the HTML file it writes; nothing is vendored) and Chromium (its headless test,
# python/tests/test_viewer.py, loads that file with software WebGL and reads a screenshot).
PRIMER_PACKAGES=(cmake g++ libeigen3-dev liburdfdom-dev catch2 liborocos-kdl-dev gnuplot-nox ffmpeg
                 libbenchmark-dev libnlopt-cxx-dev libyaml-cpp-dev
                 libdart-dev libdart-utils-urdf-dev libdart-external-ikfast-dev
                 python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
                 libjs-three chromium)

primer_log() { printf '[primer] %s\n' "$*" >&2; }

primer_missing_packages() {
  local p
  for p in "${PRIMER_PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      printf '%s\n' "$p"
    fi
  done
}

primer_install_packages() {
  if ! command -v dpkg-query >/dev/null 2>&1; then
    primer_log "dpkg-query not found: not a Debian system; install these yourself: ${PRIMER_PACKAGES[*]}"
    return 0
  fi
  local missing
  mapfile -t missing < <(primer_missing_packages)
  if [ "${#missing[@]}" -eq 0 ]; then
    return 0
  fi
  primer_log "installing missing Debian packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo=(sudo)
    else
      primer_log "not root and no sudo: install these packages first: ${missing[*]}"
      return 1
    fi
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q || return 1
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    "${missing[@]}" || return 1
  mapfile -t missing < <(primer_missing_packages)
  if [ "${#missing[@]}" -ne 0 ]; then
    primer_log "still missing after apt-get install: ${missing[*]}"
    return 1
  fi
}

# primer_configure_build BUILD_DIR BUILD_TYPE CXX_FLAGS [extra cmake args...]
# (PRIMER_BUILD_TARGETS, if set: only these targets, space-separated)
# Configures (CMAKE_CXX_FLAGS is set explicitly every time, so switching flags in an existing
# build directory takes effect) and builds with all cores.
primer_configure_build() {
  local dir="$1" type="$2" flags="$3"
  shift 3
  cmake -S "$PRIMER_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE="$type" -DCMAKE_CXX_FLAGS="$flags" "$@" &&
    cmake --build "$dir" -j"$(nproc)" ${PRIMER_BUILD_TARGETS:+--target $PRIMER_BUILD_TARGETS}
}
