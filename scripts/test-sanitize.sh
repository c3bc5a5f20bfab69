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
cmake --build --preset native-sanitize --parallel 2 --target test_bvh_reader test_bvh_real_files test_bvh_writer test_motion
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --preset native-sanitize -R "^(Bvh|Motion)" --parallel 2
