// Any units, any up axis: one demo walk and a model built from it, in centimetres, metres,
// inches, metres with Z up and CMU's 5.66 cm units with Z up. Each is drawn at the same size
// and place (the camera, the mannequin's proportions, the dots and the grid follow the figure's
// inferred height and up axis): the rendered frame matches the centimetre one (averaged over 8 x 8 pixel cells, as the view's
// adaptive resolution may draw it at another size),
// and the figure fills a sensible part of the view. The models are loaded one after another
// while the synthesised walk is shown (a new model used to re-pose the old figure: a crumpled
// blob at the old model's scale).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { startApp, stopApp, openApp, clearApp, dropFiles, changedFraction, averagedCells, artifactsDir } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';
import { convertBvh } from '../support/make-bvh.mjs';

const variants = [
  ['cm', { scale: 1 }],
  ['m', { scale: 0.01 }],
  ['inch', { scale: 1 / 2.54 }],
  ['m-zup', { scale: 0.01, zUp: true }],
  ['cmu-zup', { scale: 1 / 5.66, zUp: true }],
];

let app;
const walks = {};
const models = {};
before(async () => {
  app = await startApp();
  const wasm = await loadWasm();
  const demo = { actors: 1, takes: 2 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  for (const [label, options] of variants) {
    walks[label] = convertBvh(files[0].text, options);
    const motions = files.map((f) => wasm.parseBvh(convertBvh(f.text, options), f.name).motion);
    const synthesizer = wasm.buildSynthesizer(motions, files.map((f) => f.name), { sources: 3, positive: true, restarts: 1, maxIterations: 15, seed: 5 });
    models[label] = synthesizer.toJson();
    synthesizer.delete();
    for (const m of motions) m.delete();
  }
});
after(() => stopApp(app));

/** The canvas as drawn (no page text over it), paused at frame 0; saved in test-artifacts/. */
async function renderedFrame(page, name) {
  await page.$eval('#scrubber', (s) => {
    s.value = '0';
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const url = await page.$eval('#viewport', (c) => c.toDataURL('image/png'));
  const buffer = Buffer.from(url.slice(url.indexOf(',') + 1), 'base64');
  mkdirSync(artifactsDir, { recursive: true });
  writeFileSync(join(artifactsDir, `${name}.png`), buffer);
  return PNG.sync.read(buffer);
}

/** The bright figure's box as fractions of the image: {top, bottom, left, right}. */
function figureBox(png, level = 120) {
  let top = Infinity;
  let bottom = -Infinity;
  let left = Infinity;
  let right = -Infinity;
  for (let y = 0; y < png.height; ++y)
    for (let x = 0; x < png.width; ++x) {
      const i = (y * png.width + x) * 4;
      if (Math.max(png.data[i], png.data[i + 1], png.data[i + 2]) <= level) continue;
      top = Math.min(top, y);
      bottom = Math.max(bottom, y);
      left = Math.min(left, x);
      right = Math.max(right, x);
    }
  return { top: top / png.height, bottom: (bottom + 1) / png.height, left: left / png.width, right: (right + 1) / png.width };
}

function assertFramed(png, what) {
  const box = figureBox(png);
  const height = box.bottom - box.top;
  const middle = (box.left + box.right) / 2;
  assert.ok(height > 0.35 && height < 0.7, `${what}: the figure is ${(100 * height).toFixed(1)}% of the view's height`);
  assert.ok(middle > 0.3 && middle < 0.7, `${what}: the figure's middle is at ${(100 * middle).toFixed(1)}% of the width`);
  assert.ok(box.top > 0.05 && box.bottom < 0.95, `${what}: the figure is cut (${JSON.stringify(box)})`);
  return height;
}

async function setDisplay(page, mode) {
  await page.check(`input[name=display][value=${mode}]`);
}

test('a walk and its model in cm, m, inches, Z-up and CMU units: same size, same place, same pixels', async () => {
  const { page, errors } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 });
  await clearApp(page);
  const reference = {};
  const report = [];
  for (const [label] of variants) {
    const name = `walk_${label}.bvh`;
    await dropFiles(page, 'body', [{ name, text: walks[label] }]);
    await page.waitForFunction((n) => document.body.dataset.loaded === n, name, { timeout: 30_000 });
    for (const mode of ['mannequin', 'points']) {
      await setDisplay(page, mode);
      const png = await renderedFrame(page, `units-file-${label}-${mode}`);
      const height = assertFramed(png, `${label} file, ${mode}`);
      reference[mode] ??= png;
      const changed = changedFraction(averagedCells(reference[mode]), averagedCells(png));
      report.push(`${label} file ${mode}: figure ${(100 * height).toFixed(1)}% high, ${(100 * changed).toFixed(2)}% of pixels differ from cm`);
      assert.ok(changed < 0.01, `${label} file, ${mode}: ${(100 * changed).toFixed(2)}% of the pixels differ from the centimetre walk`);
    }
  }
  // Models one after another, each loaded while the previous one's walker is on the stage.
  const synthReference = {};
  for (const [label] of variants) {
    await setDisplay(page, 'mannequin');
    await page.setInputFiles('#model-input', { name: `model_${label}.json`, mimeType: 'application/json', buffer: Buffer.from(models[label]) });
    await page.waitForFunction((file) => document.getElementById('status').textContent === `Loaded the model ${file}`, `model_${label}.json`, { timeout: 30_000 });
    assert.equal(await page.evaluate(() => document.body.dataset.loaded), 'synthesis');
    for (const mode of ['mannequin', 'points']) {
      await setDisplay(page, mode);
      const png = await renderedFrame(page, `units-synth-${label}-${mode}`);
      const height = assertFramed(png, `${label} model, ${mode}`);
      synthReference[mode] ??= png;
      const changed = changedFraction(averagedCells(synthReference[mode]), averagedCells(png));
      report.push(`${label} model ${mode}: figure ${(100 * height).toFixed(1)}% high, ${(100 * changed).toFixed(2)}% of pixels differ from cm`);
      assert.ok(changed < 0.01, `${label} model, ${mode}: ${(100 * changed).toFixed(2)}% of the pixels differ from the centimetre model`);
    }
  }
  console.log(report.join('\n'));
  assert.deepEqual(errors, []);
  await page.close();
});
