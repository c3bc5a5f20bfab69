// The wasm side of bench/bench_sweep.cpp: the Fig. 1 sweep (PCA, FastICA, anechoic with and
// without positive weights, n = 1..8, warm-started) with the page's fit options (web/sweep-pool.js
// sweepOptions) on the same demo X, under Node in one thread, then natively (`bench_sweep ACTORS w
// 1 30`, when built), for the sweep's wasm / native ratio. CPU seconds (process.cpuUsage: V8's
// compiler threads included) beside wall time: the machine is shared.
//   node bench/sweep.mjs [actors]     (default 1: 15 walks, 150 rows)
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { loadWasm } from '../tests/support/wasm.mjs';
import { sweepOptions } from '../web/sweep-pool.js';

const wasm = await loadWasm();
const actors = Math.max(1, Number(process.argv[2] ?? 1));
const files = wasm.generateDemoCorpus({ actors });
const motions = files.map((f) => wasm.parseBvh(f.text, f.name).motion);
// X as `anechoic analyze` and bench_sweep build it (default dataset options, no fit wanted).
const { X } = wasm.analyse(motions, files.map((f) => f.name), { sources: 1, restarts: 1, maxIterations: 0, fitEmotions: false }, null).dataset;
for (const m of motions) m.delete();

const cpuSeconds = () => { const { user, system } = process.cpuUsage(); return (user + system) / 1e6; };
const started = performance.now();
const cpuStarted = cpuSeconds();
const result = wasm.baselineSweep(X, { ...sweepOptions, minSources: 1, maxSources: 8 }, null);
const seconds = (performance.now() - started) / 1000;
const cpu = cpuSeconds() - cpuStarted;
const positive = result.methods.indexOf('anechoic-positive');
console.log(JSON.stringify({
  bench: 'sweep_refits', options: 'page', build: 'wasm', variant: 'warm', files: files.length, rows: X.rows, threads: 1,
  restarts: sweepOptions.restarts, iterations: sweepOptions.maxIterations, seconds: +seconds.toFixed(2), cpu_seconds: +cpu.toFixed(2),
  vaf_anechoic_positive_8: +result.vaf[positive][7].toFixed(6),
}));

const native = fileURLToPath(new URL('../build/native/bench_sweep', import.meta.url));
if (existsSync(native)) {
  const run = spawnSync(native, [String(actors), 'w', String(sweepOptions.restarts), String(sweepOptions.maxIterations)], { encoding: 'utf8' });
  const line = (run.stdout ?? '').split('\n').find((l) => l.includes('"sweep_refits"'));
  if (line) console.log(line.replace('"bench":"sweep_refits"', '"bench":"sweep_refits","options":"page"'));
  else process.stderr.write(`sweep.mjs: note, bench_sweep gave no result (exit ${run.status})\n`);
} else process.stderr.write('sweep.mjs: note, build/native/bench_sweep missing: no native side\n');
