// Share-link size and fidelity report (not a test; run by hand):
//   node tests/js/share-link-measure.mjs [model.json ...]
// Without arguments it builds the demo model of tests/js/share-link.test.mjs (10 walks), the app's
// demo corpus with one take (65 walks, the app's default analysis settings) and, when
// ../shared/data is present, a model of the Bandai walks (default settings). Prints the
// link length, the deflated bytes each table adds (header JSON, then the integer tables, each
// style's tables summed over styles), and the stimulus difference (share-link-fidelity.mjs).
import { existsSync, readFileSync, readdirSync } from 'node:fs';
import { deflateSync } from 'fflate';
import { loadWasm, sharedData } from '../support/wasm.mjs';
import { packModelV3 } from '../../web/exports/model-pack-v3.js';
import { makeShareLink, readShareLink } from '../../web/exports/share-link.js';
import { stimulusDifference } from './share-link-fidelity.mjs';

const wasm = await loadWasm();
const deflated = (bytes) => deflateSync(bytes, { level: 9 }).length;

export function demoModel(demo, options) {
  const layout = wasm.demoCorpusLayout(demo);
  const motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
  const synthesizer = wasm.buildSynthesizer(motions, layout.map((t) => t.name), options);
  for (const m of motions) m.delete();
  const text = synthesizer.toJson();
  synthesizer.delete();
  return text;
}

function bandaiModel() {
  const folder = `${sharedData}bandai-d1-walk/`;
  const names = readdirSync(folder).filter((n) => n.endsWith('.bvh')).sort();
  const motions = names.map((n) => wasm.parseBvh(readFileSync(folder + n, 'utf8'), n).motion);
  const synthesizer = wasm.buildSynthesizer(motions, names, { sources: 3, positive: true });
  for (const m of motions) m.delete();
  const text = synthesizer.toJson();
  synthesizer.delete();
  return text;
}

const models = process.argv.length > 2
  ? process.argv.slice(2).map((file) => [file, readFileSync(file, 'utf8')])
  : [['demo, 10 walks', demoModel({ actors: 2, takes: 1 }, { sources: 3, positive: true, restarts: 1, maxIterations: 15, seed: 5 })],
    ['demo, 65 walks', demoModel({ actors: 13, takes: 1 }, { sources: 3, positive: true })],
    ...(existsSync(`${sharedData}bandai-d1-walk`) ? [['Bandai walks', bandaiModel()]] : [])];

for (const [name, text] of models) {
  const sections = [];
  const { neutral } = JSON.parse(text);
  const packed = packModelV3(text, undefined, sections);
  const link = makeShareLink({ model: text, styles: { angry: 0.5 }, view: { mode: 'points' } }, 'http://x/');
  console.log(`${name}: JSON ${text.length} B, packed ${packed.length} B, deflated ${deflated(packed)} B, link ${link.length - 9} chars`);
  const cost = new Map();
  sections.forEach(([section, from], i) => {
    const to = i + 1 < sections.length ? sections[i + 1][1] : packed.length;
    const [style, table] = section.split('.');
    const key = table ? `${style === neutral ? 'neutral' : 'styles'}: ${table}` : section;
    cost.set(key, (cost.get(key) ?? 0) + deflated(packed.subarray(0, to)) - deflated(packed.subarray(0, from)));
  });
  for (const [section, bytes] of cost) console.log(`  ${section.padEnd(40)} ${String(bytes).padStart(6)} B deflated`);
  const original = wasm.synthesizerFromJson(text);
  const shared = wasm.synthesizerFromJson(readShareLink(link.slice(9)).model);
  const d = stimulusDifference(original, shared, { pelvisPoint: JSON.parse(text).skeleton.translationJoint });
  const own = stimulusDifference(original, shared, { pelvisPoint: JSON.parse(text).skeleton.translationJoint, lock: null });
  console.log(`  poses within ${d.poseCm.toFixed(3)} cm of a 1.7 m body (worst: ${d.where}), root path within ${(100 * d.rootPath).toFixed(2)}% of the stride (stride vector ${(100 * d.stride).toFixed(2)}%), cycle duration within ${(100 * d.cycleSeconds).toFixed(4)}%; with the receiver's own foot lock ${own.poseCm.toFixed(3)} cm (worst: ${own.where})`);
  original.delete();
  shared.delete();
}
