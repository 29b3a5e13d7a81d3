#!/usr/bin/env bash
# Installs the dependencies if needed, builds ealio with its tests and runs them with ctest.
#   scripts/test.sh             Release build in build/
#   scripts/test.sh --sanitize  AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh

build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release -DEALIO_BUILD_TESTS=ON)
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-asan
  # -O1 keeps the sanitized build and run fast enough for CI; -g1 (line tables only) keeps
  # file:line in the reports at a fraction of the full debug information's build time; benchmarks
  # are not built there.
  cmake_args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
              "-DEALIO_SANITIZERS=address;undefined" -DEALIO_BUILD_BENCHMARKS=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
jobs=$(nproc)
cmake -S . -B "$build_dir" "${cmake_args[@]}"
cmake --build "$build_dir" -j "$jobs"
ctest_args=()
# The suite smoke and the long-run gate are Release-speed jobs; under the sanitizers the first
# only repeats the apps tests and the second is not built (no benchmarks there).
[ "$build_dir" = build-asan ] && ctest_args=(-LE 'suite|long')
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${ctest_args[@]}"
