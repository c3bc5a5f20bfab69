// Stimulus sets: the 12-stimulus design of the reproducibility tests (tests/support/stimuli.mjs,
// 1 s at 30 fps each, Troje 15 dots with noise, scrambling and lifetime dots) on a model fitted to a
// small demo corpus, made by the native CLI (`anechoic stimuli`, CSV + BVH + manifests, files
// written) and by the wasm module under Node (the same CSV and BVH text in memory); median of
// repeats. Also one 3 s, 60 fps point-light stimulus (180 frames) on its own. Prints JSON lines.
//   node bench/stimuli.mjs [repeats]
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { twelveStimuliDesign } from '../tests/support/stimuli.mjs';

const repeats = Math.max(1, Number(process.argv[2] ?? 3));
const binary = fileURLToPath(new URL('../build/native/anechoic', import.meta.url));
if (!existsSync(binary)) {
  console.error('stimuli bench: skipped, native CLI absent (bash scripts/build-native.sh)');
  process.exit(0);
}
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];
const dir = mkdtempSync(join(tmpdir(), 'anechoic-bench-stimuli-'));
const run = (args) => {
  const r = spawnSync(binary, args, { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(r.stderr);
};
try {
  run(['demo', '--out', join(dir, 'corpus'), '--actors', '2', '--takes', '1']);
  run(['synth', '--fit', join(dir, 'corpus'), '--model-out', join(dir, 'model.json'), '--seed', '1']);
  const design = JSON.stringify(twelveStimuliDesign);
  const long = JSON.stringify({ format: 'anechoic-lab-stimulus-design', version: 1,
    base: { dotSet: 'troje15', duration: 3, durationUnit: 's', fps: 60, width: 1280, height: 720 } });
  writeFileSync(join(dir, 'design.json'), design);
  writeFileSync(join(dir, 'long.json'), long);
  const cli = (file) => {
    const times = [];
    for (let r = 0; r < repeats; r++) {
      const start = performance.now();
      run(['stimuli', join(dir, file), '--model', join(dir, 'model.json'), '--out', join(dir, `out-${r}`)]);
      times.push(performance.now() - start);
    }
    return +median(times).toFixed(1);
  };
  console.log(JSON.stringify({ bench: 'stimulus_set_12', build: 'native', stimuli: 12, frames_each: 30, repeats,
    cli_total_ms: cli('design.json'), note: 'process start and model load included' }));
  console.log(JSON.stringify({ bench: 'stimulus_3s_60fps', build: 'native', frames: 180, repeats,
    cli_total_ms: cli('long.json'), real_time_ms: 3000 }));
  if (existsSync(fileURLToPath(new URL('../public/wasm/anechoic.wasm', import.meta.url)))) {
    const { loadWasm } = await import('../tests/support/wasm.mjs');
    const wasm = await loadWasm();
    const modelText = readFileSync(join(dir, 'model.json'), 'utf8');
    let start = performance.now();
    const studio = wasm.stimulusStudioFromJson(modelText);
    const loadMs = performance.now() - start;
    const times = [];
    for (let r = 0; r < repeats; r++) {
      start = performance.now();
      for (let i = 0; i < 12; i++) studio.make(design, i, true);
      times.push(performance.now() - start);
    }
    start = performance.now();
    studio.make(long, 0, false);
    const longMs = performance.now() - start;
    studio.delete();
    console.log(JSON.stringify({ bench: 'stimulus_set_12', build: 'wasm', stimuli: 12, frames_each: 30, repeats,
      model_load_ms: +loadMs.toFixed(1), set_ms: +median(times).toFixed(1) }));
    console.log(JSON.stringify({ bench: 'stimulus_3s_60fps', build: 'wasm', frames: 180, coordinates_ms: +longMs.toFixed(1),
      real_time_ms: 3000, ratio_to_real_time: +(3000 / longMs).toFixed(1) }));
  } else {
    console.error('stimuli bench: wasm part skipped, public/wasm absent (bash scripts/build-wasm.sh)');
  }
} finally {
  rmSync(dir, { recursive: true, force: true });
}
