#!/usr/bin/env bash
# npm run bench: builds native and wasm (Release), then runs every benchmark into bench/RESULTS.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-native.sh >/dev/null
(flock 9; cmake --build --preset native --target native_benchmarks >/dev/null) 9>build/.native.lock
bash scripts/build-wasm.sh >/dev/null
# The wasm twins of the pure-core benchmarks (bench_synthesis, bench_emotion), same lock as the module.
(flock 9; NODE_PATH=/usr/share/nodejs cmake --build --preset wasm --target wasm_benchmarks >/dev/null) 9>build/.wasm.lock
npx vite build --logLevel warn
node bench/run.mjs "$@"
