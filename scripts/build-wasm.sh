#!/usr/bin/env bash
# Builds the wasm core into public/wasm/ (anechoic.js + anechoic.wasm). Incremental.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p build
# One wasm build at a time (parallel npm scripts share the build tree).
exec 9>build/.wasm.lock
flock 9
# emcc -O2 and above runs Debian's acorn under Node.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
if [ ! -f build/wasm/build.ninja ]; then
  cmake --preset wasm >/dev/null
fi
cmake --build --preset wasm
