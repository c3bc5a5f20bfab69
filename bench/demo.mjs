// Wasm demo-corpus speed under Node: the 195 default walks as Motion handles
// (generateDemoMotion) and as BVH text (generateDemoCorpus = the same walks + writeBvh), the
// median of repeated passes; the text cost is the difference. Prints one JSON line.
//   node bench/demo.mjs [repeats]
import { loadWasm } from '../tests/support/wasm.mjs';

const repeats = Math.max(1, Number(process.argv[2] ?? 3));
const wasm = await loadWasm();
const count = wasm.demoCorpusLayout({}).length;
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const motionMs = [], corpusMs = [];
let bytes = 0;
for (let r = 0; r < repeats; r++) {
  let start = performance.now();
  for (let i = 0; i < count; i++) wasm.generateDemoMotion({}, i).delete();
  motionMs.push(performance.now() - start);
  start = performance.now();
  const files = wasm.generateDemoCorpus({});
  corpusMs.push(performance.now() - start);
  bytes = files.reduce((sum, f) => sum + f.text.length, 0);
}
const textMs = median(corpusMs) - median(motionMs);
console.log(JSON.stringify({
  bench: 'demo_corpus', build: 'wasm', files: count, bytes, repeats,
  generate_motions_ms: +median(motionMs).toFixed(1), corpus_as_text_ms: +median(corpusMs).toFixed(1),
  write_bvh_text_ms: +textMs.toFixed(1), text_mb_per_s: +(bytes / 1e3 / textMs).toFixed(1),
}));
