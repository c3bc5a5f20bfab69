#!/usr/bin/env bash
# Runs node test files JOBS at a time, each in its own `node --test` with its own log, in the order
# given (put the longest first), and prints each file's wall and CPU time as it ends: on a 2-core
# machine the CPU a file costs (its headless Chromium included) is what decides the suite's length.
# Usage: scripts/run-test-files.sh JOBS LOGDIR FILE...   Exit status: non-zero if any file failed;
# the logs of the failed files are printed whole at the end.
set -uo pipefail
jobs=$1 logdir=$2; shift 2
mkdir -p "$logdir"

run_one() {
  local file=$1 log start cpu
  log="$logdir/$(basename "$file" .mjs).log"
  start=$SECONDS
  rm -f "$log.chromium"
  ANECHOIC_CHROMIUM_CPU_FILE="$log.chromium" node --test "$file" > "$log" 2>&1
  local status=$?
  times > "$log.times"
  # Node's CPU (and what it waited for) plus Chromium's, which its browser process does not wait for.
  local chromium=0
  [ -f "$log.chromium" ] && chromium=$(awk '{ ms[$1] = $2 } END { for (p in ms) t += ms[p]; printf "%d", t / 1000 }' "$log.chromium")
  cpu=$(awk -v extra="$chromium" -f "$(dirname "$0")/children-cpu.awk" "$log.times")
  rm -f "$log.times" "$log.chromium"
  echo "$cpu $chromium" >> "$logdir/cpu"
  local summary
  summary=$(grep -E '^# (pass|fail|skipped) ' "$log" | tr '\n' ' ')
  if [ "$status" -eq 0 ]; then
    printf '  ok   %-36s %4d s, CPU %4d s (Chromium %4d s)  %s\n' "$(basename "$file")" $((SECONDS - start)) "$cpu" "$chromium" "$summary"
  else
    printf '  FAIL %-36s %4d s, CPU %4d s (Chromium %4d s)  %s\n' "$(basename "$file")" $((SECONDS - start)) "$cpu" "$chromium" "$summary"
    touch "$log.failed"
  fi
  return "$status"
}

rm -f "$logdir"/*.failed "$logdir/cpu"
running=0
for file in "$@"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
  run_one "$file" &
  running=$((running + 1))
done
wait
# The stage's own CPU figure cannot see Chromium's processes: the files' sum here can.
awk '{ cpu += $1; chromium += $2 } END { printf "  %d files: CPU %d s in all, Chromium %d s of it\n", NR, cpu, chromium }' "$logdir/cpu"

failed=0
for marker in "$logdir"/*.failed; do
  [ -e "$marker" ] || continue
  failed=1
  printf '\n---- %s ----\n' "$(basename "${marker%.failed}")"
  cat "${marker%.failed}"
done
exit "$failed"
