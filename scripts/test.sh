#!/usr/bin/env bash
# Every test: C++ (ctest), the wasm module under Node, the page in headless Chromium.
# Runs all stages even when one fails, then exits non-zero if any did.
set -uo pipefail
cd "$(dirname "$0")/.."
failed=()
stage() {
  local name=$1; shift
  printf '\n==== %s ====\n' "$name"
  "$@" || failed+=("$name")
}

stage "format and lint" bash scripts/lint.sh
stage "native build" bash scripts/build-native.sh
stage "C++ tests (ctest)" ctest --preset native -j 2
stage "BVH parser under ASan + UBSan" bash scripts/test-sanitize.sh
stage "wasm build" bash scripts/build-wasm.sh
stage "wasm module under Node" node --test tests/js/
stage "front-end build" npx vite build --logLevel warn
stage "browser end-to-end (headless Chromium)" node --test --test-concurrency=1 tests/e2e/

if [ ${#failed[@]} -gt 0 ]; then
  printf '\nFAILED stages: %s\n' "${failed[*]}"
  exit 1
fi
printf '\nall test stages passed\n'
