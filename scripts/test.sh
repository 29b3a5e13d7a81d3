#!/usr/bin/env bash
# Installs the dependencies if needed, builds ealio with its tests and runs them with ctest.
#   scripts/test.sh                       Release build in build/
#   scripts/test.sh --sanitize            AddressSanitizer + UndefinedBehaviorSanitizer build in
#                                         build-asan/, every test but the Release-speed jobs
#   scripts/test.sh --sanitize-libraries  the same for the library floors only (core, io,
#                                         factors, mapping, degeneracy): what parses input and
#                                         what indexes arrays (13 min from scratch on 2 cores)
#   scripts/test.sh --sanitize-threads    ThreadSanitizer build in build-tsan/, the tests that run
#                                         the thread pool and the odometry on several threads
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh

build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release -DEALIO_BUILD_TESTS=ON)
build_targets=()
ctest_labels=()
if [ "${1:-}" = "--sanitize-libraries" ]; then
  build_targets=(--target ealio_core_tests ealio_io_tests ealio_factors_tests ealio_mapping_tests
                 ealio_degeneracy_tests)
  ctest_labels=(-L '^(core|io|factors|mapping|degeneracy)$')
fi
if [ "${1:-}" = "--sanitize" ] || [ "${1:-}" = "--sanitize-libraries" ]; then
  build_dir=build-asan
  # -O1 keeps the sanitized build and run fast enough for CI; -g1 (line tables only) keeps
  # file:line in the reports at a fraction of the full debug information's build time; benchmarks
  # are not built there.
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
              "-DEALIO_SANITIZERS=address;undefined" -DEALIO_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
if [ "${1:-}" = "--sanitize-threads" ]; then
  build_dir=build-tsan
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
              -DEALIO_SANITIZERS=thread -DEALIO_BUILD_BENCHMARKS=OFF)
  build_targets=(--target ealio_core_tests ealio_lio_tests)
  export TSAN_OPTIONS="suppressions=$PWD/test/tsan.supp:halt_on_error=1:report_signal_unsafe=0"
fi
jobs=$(nproc)
cmake -S . -B "$build_dir" "${cmake_args[@]}"
cmake --build "$build_dir" -j "$jobs" "${build_targets[@]}"
ctest_args=()
# The suite smoke and the long-run gate are Release-speed jobs; under the sanitizers the first
# only repeats the apps tests and the second is not built (no benchmarks there).
[ "$build_dir" = build-asan ] && ctest_args=(-LE 'suite|long')
[ "$build_dir" = build-tsan ] && ctest_args=(-R 'ThreadPool|ParallelFor|ThreadCount')
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${ctest_args[@]}" "${ctest_labels[@]}"
