# CPU seconds (user + sys) of a shell's finished children, from the output of bash's `times`
# (second line: "0m1.234s 0m0.567s"), plus `extra` (seconds counted elsewhere); whole seconds.
# Usage: awk -v extra=N -f scripts/children-cpu.awk TIMES_FILE
NR == 2 {
  t = 0
  for (i = 1; i <= 2; i++) { split($i, p, /[ms]/); t += p[1] * 60 + p[2] }
  printf "%d", t + extra
}
