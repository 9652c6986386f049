#!/usr/bin/env bash
# Installs what is missing, builds primer and runs every test. Exit status = test result.
#   tools/test.sh              Release build in build/            (or $PRIMER_BUILD_DIR)
#   tools/test.sh --sanitize   ASan + UBSan build of the C++ tests in build-asan/ (or $PRIMER_BUILD_DIR)
#   tools/test.sh --tsan       ThreadSanitizer build in build-tsan/ (or $PRIMER_BUILD_DIR)
#   tools/test.sh --clang      the same with clang++ (build-clang/, build-clang-asan/, build-clang-tsan/)
# Extra arguments after `--` go to ctest (e.g. tools/test.sh -- -R urdf -j2).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

mode=release
compiler=default
ctest_args=()
mode_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) mode=asan ;;
    --tsan) mode=tsan ;;
    --clang) compiler=clang ;;
    --) shift; ctest_args=("$@"); break ;;
    -h|--help) sed -n '2,7p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) primer_log "unknown argument '$1' (try --help)"; exit 2 ;;
  esac
  shift
done

case "$mode" in
  release)
    suffix=""
    type=Release
    flags="" ;;
  asan)
    suffix="-asan"
    type=RelWithDebInfo
    # EIGEN_MALLOC_ALREADY_ALIGNED=1: under ASan (__SANITIZE_ADDRESS__) Eigen would switch to its
    # own aligned allocator, so a matrix that Debian's unsanitized DART allocates with malloc and an
    # ASan translation unit frees (or the reverse) would be a false heap-buffer-overflow. 1 is what
    # Debian's Eigen picks on 64-bit glibc with 16-byte alignment (no -mavx), and ASan's malloc is
    # 16-byte aligned too: the ctest sanitizer_check checks both, and that an overflow is caught.
    flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
    # The C++ tests only, at -O1 with line tables (the CI's time budget, docs/reliability.md): no
    # examples and no benchmarks; no Python module, since an ASan extension cannot be loaded by
    # the unsanitized /usr/bin/python3.
    mode_args=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DPRIMER_BUILD_EXAMPLES=OFF
               -DPRIMER_WITH_PYTHON=OFF -DPRIMER_BUILD_BENCH=OFF)
    export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1}"
    export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" ;;
  tsan)
    suffix="-tsan"
    type=RelWithDebInfo
    flags="-fsanitize=thread -fno-omit-frame-pointer"
    export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}" ;;
esac

extra=("${mode_args[@]+"${mode_args[@]}"}")
if [ "$compiler" = clang ]; then
  PRIMER_PACKAGES+=(clang)
  dir="${PRIMER_BUILD_DIR:-$PRIMER_ROOT/build-clang$suffix}"
  extra+=(-DCMAKE_CXX_COMPILER=clang++)
else
  dir="${PRIMER_BUILD_DIR:-$PRIMER_ROOT/build$suffix}"
fi

primer_install_packages
primer_log "build: $dir ($type${flags:+, $flags}${extra[*]:+, ${extra[*]}})"
primer_configure_build "$dir" "$type" "$flags" "${extra[@]+"${extra[@]}"}"
cd "$dir"
ctest --output-on-failure "${ctest_args[@]+"${ctest_args[@]}"}"
