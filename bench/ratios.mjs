// The comparisons quoted from a benchmark run: each rule reads the records of one run.
export function ratios(byBench) {
  const lines = [];
  const rows = (name) => byBench.get(name) ?? [];
  const median = (r) => r.mb_per_s_median ?? r.median;
  const parse = rows('parse');
  const native = parse.find((r) => r.parser === 'native');
  const wasm = parse.find((r) => r.parser === 'wasm');
  const three = parse.find((r) => r.parser === 'threejs');
  if (native && wasm) lines.push(`BVH parsing, wasm / native throughput: ${(median(wasm) / median(native)).toFixed(2)}`);
  if (wasm && three) lines.push(`BVH parsing, wasm / three.js BVHLoader throughput: ${(median(wasm) / median(three)).toFixed(2)}×`);
  if (!lines.length) lines.push('(no comparable pairs in this run)');
  return lines;
}
