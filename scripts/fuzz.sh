#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in build-fuzz/, and runs each for SECONDS (default 30) on a copy
# of its seed corpus, so that fuzz/corpus/ never grows here. A crash, a leak, a timeout, an
# out-of-memory or a sanitizer report fails the script; the input that caused it is kept in
# build-fuzz/fuzz_runs/<target>/ (crash-*, leak-*, timeout-*, oom-*), and
#   build-fuzz/fuzz/<target> <that file>
# replays it.
#   scripts/fuzz.sh [SECONDS]
#   FUZZ_TARGETS="fuzz_livox fuzz_config" scripts/fuzz.sh 300
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
targets=(${FUZZ_TARGETS:-fuzz_bag_reader fuzz_pointcloud2 fuzz_livox fuzz_config fuzz_ply fuzz_tf fuzz_ros2_bag fuzz_cdr})
scripts/install_deps.sh --fuzz

root=$PWD
build_dir=build-fuzz
start=$(date +%s)
# -O1 -g1 as in the sanitizer build: a quick build, and fast enough to fuzz. Only the libraries
# the fuzz targets link are built.
mkdir -p "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DEALIO_BUILD_FUZZERS=ON -DEALIO_BUILD_TESTS=OFF \
  -DEALIO_BUILD_APPS=OFF -DEALIO_BUILD_BENCHMARKS=OFF > "$build_dir/configure.log" 2>&1 ||
  { cat "$build_dir/configure.log"; exit 1; }
cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]}"
echo "fuzz: built ${targets[*]} in $(( $(date +%s) - start )) s"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
failed=()
for target in "${targets[@]}"; do
  work="$build_dir/fuzz_runs/$target"
  rm -rf "$work"
  mkdir -p "$work/corpus"
  cp fuzz/corpus/"$target"/* "$work/corpus/"
  dict=()
  case "$target" in
    fuzz_bag_reader) dict=(-dict="$root/fuzz/dict/bag.dict") ;;
    fuzz_config) dict=(-dict="$root/fuzz/dict/yaml.dict") ;;
    fuzz_ros2_bag) dict=(-dict="$root/fuzz/dict/ros2.dict") ;;
  esac
  # Run inside the work folder: the input files and artifacts stay there.
  if (cd "$work" && TMPDIR="$PWD" "$root/$build_dir/fuzz/$target" -max_total_time="$seconds" \
        -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 -artifact_prefix=./ \
        "${dict[@]}" corpus > fuzz.log 2>&1); then
    result=ok
  else
    result=FAILED
    failed+=("$target")
  fi
  # libFuzzer's last status line: runs, coverage, corpus, exec/s.
  status=$(grep -E '^#[0-9]+' "$work/fuzz.log" | tail -1 || true)
  execs=$(grep -o 'average_exec_per_sec: *[0-9]*' "$work/fuzz.log" | grep -o '[0-9]*$' || true)
  echo "fuzz: $target $result: $status; ${execs:-?} exec/s"
  if [ "$result" = FAILED ]; then
    grep -v '^#[0-9]' "$work/fuzz.log" | tail -60
    ls "$work" | grep -E '^(crash|leak|timeout|oom|slow-unit)-' | sed "s|^|fuzz: kept $work/|" || true
  fi
done
echo "fuzz: done in $(( $(date +%s) - start )) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}"
  exit 1
fi
