#!/usr/bin/env bash
# Builds the native core, tests and CLI into build/native (or only the targets given: --target anechoic). Incremental.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
exec 9>build/.native.lock
flock 9
if [ ! -f build/native/build.ninja ]; then
  cmake --preset native >/dev/null
fi
cmake --build --preset native "$@"
