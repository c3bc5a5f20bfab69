#!/usr/bin/env bash
# Every test: the style check, C++ (ctest), the wasm module under Node, the page in headless Chromium.
# Two lanes run side by side, each stage after the one it needs, the longest work (the browser tests)
# started first:
#   native: CLI -> the rest of the build -> ctest -> Node tests (need the wasm) -> sanitizer run
#   web:    wasm build -> front-end build -> browser tests (need dist/ and the CLI), two files at a time,
#           the longest first, each file's wall and CPU time printed as it ends.
# Everything is CPU-bound on a 2-core machine, so the order only decides what finishes last; the tests
# that time frames measure the page's own behaviour under load (render scale, readout rate), not the
# machine. Every stage runs even when another fails; the exit code is non-zero if any did.
set -uo pipefail
cd "$(dirname "$0")/.."
logs=build/test-logs
mkdir -p "$logs"
rm -f "$logs"/*.failed "$logs"/*.done

# CPU seconds (user + sys) of the lane's finished children, left in $cpu: everything is CPU-bound on
# 2 cores, so a stage's CPU says what it costs better than its wall time beside the other lane.
# (times must run in the lane's own shell, not in a $(...) subshell, which has no children yet.)
children_cpu() {
  times > "$logs/.times.$1"
  cpu=$(awk -v extra=0 -f scripts/children-cpu.awk "$logs/.times.$1")
}

# stage LANE NAME COMMAND...: runs the command, its output to the lane's log, and records a failure.
stage() {
  local lane=$1 name=$2; shift 2
  local start=$SECONDS cpu before
  children_cpu "$lane"
  before=$cpu
  printf '\n==== %s ====\n' "$name"
  if "$@"; then
    children_cpu "$lane"
    printf '==== %s: passed in %d s (CPU %d s)\n' "$name" $((SECONDS - start)) $((cpu - before))
  else
    children_cpu "$lane"
    printf '==== %s: FAILED after %d s (CPU %d s)\n' "$name" $((SECONDS - start)) $((cpu - before))
    echo "$name" >> "$logs/$lane.failed"
  fi
}

native_lane() {
  stage native "native build: the CLI" bash scripts/build-native.sh --target anechoic
  touch "$logs/cli.done"
  stage native "native build: tests" bash scripts/build-native.sh
  stage native "C++ tests (ctest)" ctest --preset native -j 2
  wait_for wasm.done
  stage native "wasm module under Node (and the native CLI)" node --test tests/js/
  stage native "BVH parser under ASan + UBSan" bash scripts/test-sanitize.sh
}

web_lane() {
  stage web "wasm build" bash scripts/build-wasm.sh
  touch "$logs/wasm.done"
  stage web "front-end build" npx vite build --logLevel warn
  wait_for cli.done
  browser_tests
}

wait_for() { while [ ! -f "$logs/$1" ]; do sleep 2; done; }

# The longest files first, so that two at a time finish together; every other file after them.
browser_tests() {
  local first=(workflow instant stimulus-studio accessibility first-use validation figures session-state layout compare tour units-matrix)
  local files=() name file
  for name in "${first[@]}"; do [ -f "tests/e2e/$name.test.mjs" ] && files+=("tests/e2e/$name.test.mjs"); done
  for file in tests/e2e/*.test.mjs; do
    case " ${files[*]} " in *" $file "*) ;; *) files+=("$file") ;; esac
  done
  stage web "browser end-to-end (headless Chromium)" bash scripts/run-test-files.sh 2 "$logs/e2e" "${files[@]}"
}

stage main "format and lint" bash scripts/lint.sh

printf '\nRunning the native and the web lane side by side (logs: %s/native.log, %s/web.log)\n' "$logs" "$logs"
native_lane > "$logs/native.log" 2>&1 &
native_pid=$!
web_lane > "$logs/web.log" 2>&1 &
web_pid=$!
wait "$native_pid"
printf '\n######## native lane (CLI, build, ctest, Node tests, sanitizers)\n'
cat "$logs/native.log"
wait "$web_pid"
printf '\n######## web lane (wasm build, front-end build, browser tests)\n'
cat "$logs/web.log"

children_cpu main
printf '\nAll stages: %d s, CPU %d s (user + sys, both lanes)\n' "$SECONDS" "$cpu"

failed=$(cat "$logs"/*.failed 2>/dev/null | paste -sd ',' -)
if [ -n "$failed" ]; then
  printf '\nFAILED stages: %s\n' "$failed"
  exit 1
fi
printf '\nall test stages passed\n'
