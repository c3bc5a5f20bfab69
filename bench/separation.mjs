// Speed of the anechoic fit in wasm under Node: the same cases as bench/bench_separation.cpp
// (paper scale 1,950 x 100, n = 3, positivity, fixed restarts and iterations; row scaling).
// Prints one JSON line per measurement. Usage: node bench/separation.mjs [--quick]
import { loadWasm } from '../tests/support/wasm.mjs';

const wasm = await loadWasm();
const quick = process.argv.includes('--quick');

function measure(name, rows, restarts, iterations, print = console.log) {
  const { X } = wasm.syntheticMixture({ rows, samples: 100, sources: 3, harmonics: 6, positive: true, maxDelay: 15, noise: 0.01, seed: 7 });
  const start = performance.now();
  const cpuStart = process.cpuUsage();  // CPU time besides wall time: the fit's own cost on a shared machine
  const fit = wasm.separate(X, { sources: 3, positive: true, bandLimit: 12, maxDelay: 25, restarts, maxIterations: iterations, tolerance: 0 }, null);
  const seconds = (performance.now() - start) / 1000;
  const cpu = process.cpuUsage(cpuStart);
  const done = fit.history.length - 1;
  print(JSON.stringify({
    bench: 'separation', build: 'wasm', case: name, rows, samples: 100, sources: 3, positive: true, restarts,
    iterationsPerRestart: done, threads: 1, seconds: +seconds.toFixed(4),
    secondsPerIteration: +(seconds / (restarts * done)).toFixed(5), cpuSeconds: +((cpu.user + cpu.system) / 1e6).toFixed(4),
    vaf: +fit.vaf.toFixed(6),
    wasmHeapMB: +(wasm.HEAP8.length / 1048576).toFixed(1),
  }));
}

// The first fit in a fresh process runs partly in V8's baseline wasm code while the optimising
// tier compiles in the background (the app's first analysis pays this once): measured first as
// 'paper-scale-cold', printed after the steady-state 'paper-scale' case that the ratios compare.
const cold = [];
measure('paper-scale-cold', 1950, 2, 20, (line) => cold.push(line));
measure('paper-scale', 1950, 2, 20);
cold.forEach((line) => console.log(line));
for (const rows of [100, 1000, 5000, 20000]) {
  if (quick && rows > 5000) break;
  measure('scaling', rows, 1, 5);
}
