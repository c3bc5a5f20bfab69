// The whole pipeline in wasm under Node (the analyse binding the app's worker calls), the same
// work as bench/bench_pipeline.cpp: parse (parseBvhBytes) -> cycles -> X -> anechoic fit (n = 3,
// positivity, one start, 20 iterations, tolerance 0) -> PCA -> emotion model, on the 30 Bandai
// walks (skipped when ../shared/data is absent) and on the 195-file demo corpus. Median of
// repeated runs; one JSON line per corpus, with the wasm heap size after the runs.
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { performance } from 'node:perf_hooks';
import { loadWasm, sharedData } from '../tests/support/wasm.mjs';

const wasm = await loadWasm();
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const encoder = new TextEncoder();

function measure(corpus, files, repeats) {
  const bytes = files.map((f) => encoder.encode(f.text));
  const names = files.map((f) => f.name);
  const times = { parse_ms: [], dataset_ms: [], separation_ms: [], emotion_ms: [], total_ms: [] };
  let last;
  for (let r = 0; r <= repeats; ++r) { // run 0 warms up
    const start = performance.now();
    const motions = bytes.map((b, i) => wasm.parseBvhBytes(b, names[i]).motion);
    const parsed = performance.now();
    const began = {};
    last = wasm.analyse(motions, names, { sources: 3, positive: true, restarts: 1, maxIterations: 20, tolerance: 0 }, (p) => {
      if (p.iteration === undefined) began[p.stage] = performance.now();
    });
    const done = performance.now();
    for (const m of motions) m.delete();
    if (r === 0) continue;
    times.parse_ms.push(parsed - start);
    times.dataset_ms.push(began.separation - parsed);
    times.separation_ms.push(began.comparison - began.separation);
    times.emotion_ms.push(done - (began['emotion model'] ?? done));
    times.total_ms.push(done - start);
  }
  const record = { bench: 'pipeline', build: 'wasm', corpus, files: files.length, bytes: bytes.reduce((s, b) => s + b.length, 0),
    rows: last.dataset.X.rows, iterations: last.separation.history.length - 1, repeats };
  for (const [key, values] of Object.entries(times)) record[key] = +median(values).toFixed(1);
  Object.assign(record, { vaf: +last.separation.vaf.toFixed(5), pcaVaf: +last.pca.vaf.toFixed(5), emotionFitted: last.emotionFitted,
    wasmHeapMB: +(wasm.HEAP8.length / 1048576).toFixed(1) });
  console.log(JSON.stringify(record));
}

const folder = join(sharedData, 'bandai-d1-walk');
if (existsSync(folder)) {
  const names = readdirSync(folder).filter((f) => f.endsWith('.bvh')).sort();
  measure('bandai-30', names.map((name) => ({ name, text: readFileSync(join(folder, name), 'utf8') })), 5);
} else {
  process.stderr.write(`pipeline.mjs: skip bandai-30, shared data absent at ${folder}\n`);
}
measure('demo-195', wasm.generateDemoCorpus({}), 3);
