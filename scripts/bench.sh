#!/usr/bin/env bash
# npm run bench: builds native and wasm (Release), then runs every benchmark into bench/RESULTS.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build-native.sh >/dev/null
bash scripts/build-wasm.sh >/dev/null
npx vite build --logLevel warn
node bench/run.mjs "$@"
