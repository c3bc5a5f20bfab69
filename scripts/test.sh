#!/usr/bin/env bash
# Every test: the style check, C++ (ctest), the wasm module under Node, the page in headless Chromium.
# Two lanes run side by side, each stage after the one it needs: native (build -> ctest -> sanitizer run)
# and web (wasm build -> front-end build -> Node tests, which also run the native CLI, so they wait for
# the native build). The browser tests start as soon as the web lane is done (they need the wasm, dist/
# and the CLI, not the sanitizer run), two files at a time, the longest first; the tests that time
# frames measure the page's own behaviour under load (render scale, readout rate), not the machine.
# Every stage runs even when another fails; the exit code is non-zero if any did.
set -uo pipefail
cd "$(dirname "$0")/.."
logs=build/test-logs
mkdir -p "$logs"
rm -f "$logs"/*.failed "$logs/native-build.done"

# stage LANE NAME COMMAND...: runs the command, its output to the lane's log, and records a failure.
stage() {
  local lane=$1 name=$2; shift 2
  local start=$SECONDS
  printf '\n==== %s ====\n' "$name"
  if "$@"; then
    printf '==== %s: passed in %d s\n' "$name" $((SECONDS - start))
  else
    printf '==== %s: FAILED after %d s\n' "$name" $((SECONDS - start))
    echo "$name" >> "$logs/$lane.failed"
  fi
}

native_lane() {
  stage native "native build" bash scripts/build-native.sh
  touch "$logs/native-build.done"
  stage native "C++ tests (ctest)" ctest --preset native -j 2
  stage native "BVH parser under ASan + UBSan" bash scripts/test-sanitize.sh
}

web_lane() {
  stage web "wasm build" bash scripts/build-wasm.sh
  stage web "front-end build" npx vite build --logLevel warn
  while [ ! -f "$logs/native-build.done" ]; do sleep 2; done
  stage web "wasm module under Node (and the native CLI)" node --test tests/js/
}

stage main "format and lint" bash scripts/lint.sh

printf '\nRunning the native and the web lane side by side (logs: %s/native.log, %s/web.log)\n' "$logs" "$logs"
native_lane > "$logs/native.log" 2>&1 &
native_pid=$!
web_lane > "$logs/web.log" 2>&1 &
web_pid=$!
wait "$web_pid"
printf '\n######## web lane (wasm build, front-end build, Node tests)\n'
cat "$logs/web.log"

# The longest files first, so that two at a time finish together; every other file after them.
first=(workflow instant stimulus-studio accessibility first-use validation figures session-state layout compare tour units-matrix)
e2e_files=()
for name in "${first[@]}"; do [ -f "tests/e2e/$name.test.mjs" ] && e2e_files+=("tests/e2e/$name.test.mjs"); done
for file in tests/e2e/*.test.mjs; do
  case " ${e2e_files[*]} " in *" $file "*) ;; *) e2e_files+=("$file") ;; esac
done
stage main "browser end-to-end (headless Chromium)" node --test --test-concurrency=2 "${e2e_files[@]}"

wait "$native_pid"
printf '\n######## native lane (build, ctest, sanitizers)\n'
cat "$logs/native.log"

failed=$(cat "$logs"/*.failed 2>/dev/null | paste -sd ',' -)
if [ -n "$failed" ]; then
  printf '\nFAILED stages: %s\n' "$failed"
  exit 1
fi
printf '\nall test stages passed\n'
