// Wasm speed of turning all Bandai walks into X (paper DoFs, N = 100, middle cycle), in one
// Node process: buildDataset on parsed Motion handles, and parse (parseBvhBytes) + build.
// Median of repeated passes after a warm-up. Prints one JSON line.
//   node bench/dataset.mjs [repeats]
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { performance } from 'node:perf_hooks';
import { loadWasm, sharedData } from '../tests/support/wasm.mjs';

const folder = join(sharedData, 'bandai-d1-walk');
if (!existsSync(folder)) {
  process.stderr.write(`dataset.mjs: skip, shared data absent at ${folder}\n`);
  process.exit(0);
}
const repeats = Math.max(1, Number(process.argv[2] ?? 11));
const names = readdirSync(folder).filter((f) => f.endsWith('.bvh')).sort();
const bytes = names.map((n) => new TextEncoder().encode(readFileSync(join(folder, n), 'utf8')));
const wasm = await loadWasm();

const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const build = [];
const total = [];
let rows = 0;
for (let r = 0; r <= repeats; ++r) {
  const start = performance.now();
  const motions = bytes.map((b, i) => wasm.parseBvhBytes(b, names[i]).motion);
  const parsed = performance.now();
  const d = wasm.buildDataset(motions, names, { dofs: 'paper', selection: 'middle', samples: 100 });
  const done = performance.now();
  for (const m of motions) m.delete();
  rows = d.X.rows;
  if (r === 0) continue; // warm-up
  build.push(done - parsed);
  total.push(done - start);
}
console.log(JSON.stringify({ bench: 'dataset', runtime: 'wasm', files: names.length, rows, cols: 100,
  build_ms: +median(build).toFixed(1), parse_and_build_ms: +median(total).toFixed(1), repeats }));
