// Shared by the browser benchmarks (bench/browser.mjs, bench/first-use.mjs) and the e2e runner's CPU
// figures (tests/support/browser.mjs).
import { execFileSync } from 'node:child_process';
import { existsSync, readFileSync, readdirSync } from 'node:fs';

// CPU time (ms) used so far by this process's Chromium children, by process type (gpu-process:
// the WebGL rasteriser, SwiftShader; renderer: the page, its workers and its compositing). Per
// drawn frame, this says where a frame's time goes and, unlike frames per second, hardly depends
// on what else the machine is running. Linux only (/proc); empty elsewhere.
const clockTicks = (() => {
  try { return Number(execFileSync('getconf', ['CLK_TCK'], { encoding: 'utf8' })); } catch { return 100; }
})();
/** CPU time (ms) of each live Chromium process under this one: [{pid, type, ms}]. */
export function chromiumProcesses() {
  if (!existsSync('/proc/self/stat')) return [];
  const children = new Map();
  const stats = new Map();
  for (const entry of readdirSync('/proc')) {
    if (!/^\d+$/.test(entry)) continue;
    try {
      const stat = readFileSync(`/proc/${entry}/stat`, 'utf8');
      const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      const parent = Number(fields[1]);
      if (!children.has(parent)) children.set(parent, []);
      children.get(parent).push(Number(entry));
      stats.set(Number(entry), (Number(fields[11]) + Number(fields[12])) * (1000 / clockTicks));
    } catch { /* the process ended meanwhile */ }
  }
  const found = [];
  const visit = (pid) => {
    for (const child of children.get(pid) ?? []) {
      try {
        const commandLine = readFileSync(`/proc/${child}/cmdline`, 'utf8');
        if (commandLine.includes('chromium')) found.push({ pid: child, type: commandLine.match(/--type=([\w-]+)/)?.[1] ?? 'browser', ms: stats.get(child) });
      } catch { /* ended */ }
      visit(child);
    }
  };
  visit(process.pid);
  return found;
}

export function chromiumCpuMs() {
  const total = {};
  for (const { type, ms } of chromiumProcesses()) total[type] = (total[type] ?? 0) + ms;
  return total;
}
