// The demo corpus's default analysis (the Analyse form's defaults on the 195 demo walks), computed
// at build time with the wasm module under Node, so a first visit shows it at once: the page says
// it is the precomputed analysis and offers a live re-run. The same code as the page's worker
// (web/analysis-summary.js), the same wasm (its SHA-256 is part of the key), so it is the result a
// live run in the page gives. Computed once per wasm build: kept in build/demo-analysis/<key>.json.
//   node scripts/demo-analysis.mjs [out.json]     (vite build calls demoAnalysisJson() itself)
import { existsSync, mkdirSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { analyseMotions } from '../web/analysis-summary.js';
import { analysisKey, demoContent, sha256Hex } from '../web/analysis-key.js';
import { toTypedJson } from '../web/typed-json.js';
import { demoOptions } from '../web/demo-options.js';

const root = fileURLToPath(new URL('../', import.meta.url));

// The Analyse form's defaults (web/index.html), in readSettings' form.
export const defaultSettings = { dofs: 'paper', samples: 100, selection: 'middle', sources: 3, positive: true, method: 'anechoic', useLoopingClips: false };

/** {text, key, milliseconds, cached} of the shipped analysis, or null (with a reason) when the wasm is not built. */
export async function demoAnalysisJson({ log = () => {} } = {}) {
  const wasmDir = join(root, 'public/wasm');
  if (!existsSync(join(wasmDir, 'anechoic.wasm')) || !existsSync(join(wasmDir, 'anechoic.js')))
    return { text: null, reason: 'public/wasm is not built (scripts/build-wasm.sh)' };
  const bytes = readFileSync(join(wasmDir, 'anechoic.wasm'));
  const core = await sha256Hex(bytes);
  const { default: createAnechoicModule } = await import(join(wasmDir, 'anechoic.js'));
  const module = await createAnechoicModule({ wasmBinary: bytes });
  const layout = module.demoCorpusLayout(demoOptions);
  // As the worker's loadDemo labels them (web/worker.js) and the page keys them (file-store.js).
  const files = layout.map((trial) => {
    const { actor, take } = module.labelFromFileName(trial.name, '');
    return { name: trial.name, actor, style: trial.style, take, roleEdits: null, content: demoContent(demoOptions) };
  });
  const key = await analysisKey({ core, settings: defaultSettings, files });
  const cacheFile = join(root, 'build/demo-analysis', `${key}.json`);
  if (existsSync(cacheFile)) return { text: readFileSync(cacheFile, 'utf8'), key, cached: true };
  log(`computing the demo corpus's default analysis (${files.length} walks) for the page…`);
  const motions = layout.map((_, i) => module.generateDemoMotion(demoOptions, i));
  try {
    const { result, reply } = analyseMotions(module, motions, files, defaultSettings);
    if (!result.synthesisModel) throw new Error(`the demo analysis gave no synthesis model: ${result.synthesisReason}`);
    const text = toTypedJson({
      format: 'anechoic-lab-demo-analysis', version: 1, key, core, settings: defaultSettings, demo: demoOptions,
      files: files.length, computedAt: new Date().toISOString(), summary: reply, modelText: result.synthesisModel,
    });
    const folder = join(root, 'build/demo-analysis');
    mkdirSync(folder, { recursive: true });
    for (const old of readdirSync(folder)) rmSync(join(folder, old)); // an older wasm build's
    writeFileSync(cacheFile, text);
    return { text, key, milliseconds: reply.milliseconds, cached: false };
  } finally {
    for (const m of motions) m.delete();
  }
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const started = performance.now();
  const { text, reason, key, cached } = await demoAnalysisJson({ log: (line) => process.stderr.write(`${line}\n`) });
  if (!text) {
    process.stderr.write(`demo-analysis: ${reason}\n`);
    process.exit(1);
  }
  const out = process.argv[2] ?? join(root, 'dist/demo-analysis.json');
  writeFileSync(out, text);
  process.stderr.write(`demo-analysis: ${out} (${(text.length / 1e6).toFixed(2)} MB, key ${key.slice(0, 12)}…, ` +
    `${cached ? 'from build/demo-analysis' : 'computed'} in ${((performance.now() - started) / 1000).toFixed(1)} s)\n`);
}
