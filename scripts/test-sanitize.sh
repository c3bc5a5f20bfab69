#!/usr/bin/env bash
# The BVH parser and writer tests (self-made files and every shared BVH file) under ASan + UBSan:
# builds only those test executables in build/native-sanitize, then runs ctest -R Bvh.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
exec 9>build/.native-sanitize.lock
flock 9
if [ ! -f build/native-sanitize/build.ninja ]; then
  cmake --preset native-sanitize >/dev/null
fi
cmake --build --preset native-sanitize --parallel 2 --target test_bvh test_bvh_shared test_bvh_writer_numbers
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --preset native-sanitize -R '^Bvh' --parallel 2
