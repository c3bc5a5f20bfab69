// BVH parse speed on the Bandai walks, in one Node process: our wasm parser and three.js
// BVHLoader.parse on the same strings. MB/s = 10^6 bytes (UTF-8 length of the text) per
// second over all files; median of repeated passes, interleaved so both see the same machine
// state. Prints one JSON line per parser.
//   node bench/parse.mjs [repeats]
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { performance } from 'node:perf_hooks';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { loadWasm, sharedData } from '../tests/support/wasm.mjs';

const folder = join(sharedData, 'bandai-d1-walk');
if (!existsSync(folder)) {
  process.stderr.write(`parse.mjs: skip, shared data absent at ${folder}\n`);
  process.exit(0);
}
const repeats = Math.max(1, Number(process.argv[2] ?? 15));
const files = readdirSync(folder).filter((f) => f.endsWith('.bvh')).sort();
const texts = files.map((f) => readFileSync(join(folder, f), 'utf8'));
const bytes = texts.reduce((sum, t) => sum + Buffer.byteLength(t), 0);

const wasm = await loadWasm();
const loader = new BVHLoader();

function parseWasm() {
  let frames = 0;
  for (let i = 0; i < texts.length; ++i) {
    const { motion, diagnostics } = wasm.parseBvh(texts[i], files[i]);
    if (!motion) throw new Error(diagnostics.at(-1)?.text ?? 'parse failed');
    frames += motion.frameCount;
    motion.delete();
  }
  return frames;
}
// The same parser fed UTF-8 bytes: TextEncoder (native code) plus one copy into wasm memory.
const encoder = new TextEncoder();
function parseWasmBytes() {
  let frames = 0;
  for (let i = 0; i < texts.length; ++i) {
    const { motion, diagnostics } = wasm.parseBvhBytes(encoder.encode(texts[i]), files[i]);
    if (!motion) throw new Error(diagnostics.at(-1)?.text ?? 'parse failed');
    frames += motion.frameCount;
    motion.delete();
  }
  return frames;
}
function parseThree() {
  let frames = 0;
  for (const text of texts) frames += loader.parse(text).clip.tracks[0].times.length;
  return frames;
}

// "wasm": parseBvhBytes from a JS string (encoding included) — the fast path; "wasm-string":
// parseBvh(string), where Embind converts the string character by character.
const parsers = { wasm: parseWasmBytes, 'wasm-string': parseWasm, threejs: parseThree };
const rates = Object.fromEntries(Object.keys(parsers).map((name) => [name, []]));
const frames = {};
for (const [name, run] of Object.entries(parsers)) frames[name] = run(); // warm up (JIT, wasm tiers)
for (let r = 0; r < repeats; ++r) {
  for (const [name, run] of Object.entries(parsers)) {
    const start = performance.now();
    run();
    rates[name].push(bytes / 1e6 / ((performance.now() - start) / 1000));
  }
}
for (const name of Object.keys(parsers)) {
  const sorted = rates[name].sort((a, b) => a - b);
  const round = (v) => Math.round(v * 10) / 10;
  console.log(JSON.stringify({
    bench: 'parse', parser: name, files: files.length, bytes, frames: frames[name], repeats,
    mb_per_s_median: round(sorted[Math.floor(sorted.length / 2)]), mb_per_s_min: round(sorted[0]), mb_per_s_max: round(sorted.at(-1)),
  }));
}
