// Loads the real wasm build (public/wasm, or the folder in ANECHOIC_WASM_DIR: another build's
// anechoic.js + anechoic.wasm, to compare build flags on the same benchmarks) under Node: 3.1.6
// cannot fetch a path, so the bytes are passed as wasmBinary.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const wasmDir = process.env.ANECHOIC_WASM_DIR ? `${process.env.ANECHOIC_WASM_DIR.replace(/\/$/, '')}/`
  : fileURLToPath(new URL('../../public/wasm/', import.meta.url));

export async function loadWasm() {
  const { default: createAnechoicModule } = await import(`${wasmDir}anechoic.js`);
  return createAnechoicModule({ wasmBinary: readFileSync(`${wasmDir}anechoic.wasm`) });
}

export const sharedData = fileURLToPath(new URL('../../../shared/data/', import.meta.url));

/**
 * The model file (JSON) of a small demo corpus (2 actors, 1 take, 5 styles) fitted with 3 positive
 * sources in a few seconds: for tests that need sliders without running an analysis in the page.
 */
export function smallDemoModelJson(wasm) {
  const demo = { actors: 2, takes: 1 };
  const layout = wasm.demoCorpusLayout(demo);
  const motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
  const synthesizer = wasm.buildSynthesizer(motions, layout.map((t) => t.name), { sources: 3, positive: true, restarts: 1, maxIterations: 15, seed: 5 });
  const json = synthesizer.toJson();
  synthesizer.delete();
  for (const m of motions) m.delete();
  return json;
}
