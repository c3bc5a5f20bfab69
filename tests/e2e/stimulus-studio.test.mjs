// The Stimuli tab in headless Chromium: a stimulus set in the form is rendered frame by frame and
// saved; the saved WebM (and MP4 where this browser encodes H.264) is parsed here and has exactly
// duration x fps frames at k / fps; the PNG zip has one image per frame; the preview measures the
// display's refresh rate and says whether the fps divides it. Small images (320x240, 0.5 s) keep it cheap.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { unzipSync, strFromU8 } from 'fflate';
import { startApp, stopApp, openApp, screenshot } from '../support/browser.mjs';
import { loadWasm, smallDemoModelJson } from '../support/wasm.mjs';
import { readWebm, readMp4 } from '../support/media-container.mjs';

let app;
let modelText;
let page;
let errors;
before(async () => {
  app = await startApp();
  modelText = smallDemoModelJson(await loadWasm());
  ({ page, errors } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 }));
  await page.setInputFiles('#model-input', { name: 'model.json', mimeType: 'application/json', buffer: Buffer.from(modelText) });
  await page.waitForFunction(() => document.getElementById('status').textContent === 'Loaded the model model.json');
  await page.click('#tab-stimuli');
  await page.waitForFunction(() => document.getElementById('stimuli-panel').dataset.studio === 'ready', null, { timeout: 60_000 });
});
after(async () => {
  await page?.close();
  await stopApp(app);
});

async function setForm(values) {
  for (const [name, value] of Object.entries(values)) await page.fill(`#stim-${name}`, String(value));
  await page.dispatchEvent('#stim-fps', 'change');
}

async function renderAndSave(format) {
  await page.selectOption('#stim-format', format);
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), page.click('#stim-render')]);
  return { name: download.suggestedFilename(), bytes: readFileSync(await download.path()) };
}

test('the form shows the core\'s defaults and what this browser can encode', async () => {
  assert.equal(await page.inputValue('#stim-fps'), '60');
  assert.equal(await page.inputValue('#stim-azimuthDeg'), '90');
  assert.equal(await page.inputValue('#stim-dotSet'), 'troje15');
  await page.waitForFunction(() => document.getElementById('stim-support').dataset.webm);
  const support = await page.textContent('#stim-support');
  assert.match(support, /WebM \(VP9\) (yes|no), MP4 \(H\.264\) (yes|no); PNG frames always/);
  assert.equal(await page.getAttribute('#stim-support', 'data-webm'), 'true', 'this Chromium encodes VP9');
});

test('a WebM rendered in the page has exactly duration x fps frames, frame k at k / fps', async () => {
  await setForm({ width: 320, height: 240, duration: 0.5, fps: 30, walkerHeight: 200, dotSize: 6 });
  await page.selectOption('#stim-durationUnit', 's');
  const { name, bytes } = await renderAndSave('webm');
  assert.equal(name, 'stimulus_15frames_30fps.webm');
  const webm = readWebm(bytes);
  assert.equal(webm.codec, 'V_VP9');
  assert.equal(webm.frames.length, 15, 'frames in the file');
  // WebM times are in ms (TimecodeScale 1 ms): frame k at round(k * 1000 / 30).
  assert.deepEqual(webm.frames.map((f) => f.ms), Array.from({ length: 15 }, (_, k) => Math.round((k * 1000) / 30)));
  assert.ok(webm.frames[0].key);
  assert.match(webm.tags.COMMENT ?? '', /15 frames at 30 fps \(frame k at k\/30 s\), 320x240 px/);
  assert.match(await page.textContent('#stim-status'), /^Saved: 15 frames at 30 fps rendered in [\d.]+ s \([\d.]+× real time\)\.$/);
});

test('an MP4 (H.264) has the same frames and rate, where this browser encodes it', async (t) => {
  if ((await page.getAttribute('#stim-support', 'data-mp4')) !== 'true') {
    t.skip('this Chromium cannot encode H.264 (the page says so); the WebM path is tested above');
    return;
  }
  const { name, bytes } = await renderAndSave('mp4');
  assert.equal(name, 'stimulus_15frames_30fps.mp4');
  const mp4 = readMp4(bytes);
  assert.equal(mp4.codec, 'avc1');
  assert.equal(mp4.samples, 15);
  const total = mp4.deltas.reduce((sum, [count]) => sum + count, 0);
  assert.equal(total, 15);
  // Every frame lasts exactly 1/30 s in the track's timescale.
  for (const [, delta] of mp4.deltas) assert.equal(delta * 30, mp4.timescale, `delta ${delta} of timescale ${mp4.timescale}`);
  assert.equal(mp4.durationUnits * 30, 15 * mp4.timescale);
});

test('a PNG sequence has one image per frame, named in order', async () => {
  const { name, bytes } = await renderAndSave('png');
  assert.equal(name, 'stimulus_15frames_30fps_png.zip');
  const files = Object.keys(unzipSync(new Uint8Array(bytes))).sort();
  assert.deepEqual(files, Array.from({ length: 15 }, (_, k) => `stimulus_15frames_30fps_png/frame_${String(k).padStart(5, '0')}.png`));
  const first = unzipSync(new Uint8Array(bytes))[files[0]];
  assert.equal(strFromU8(first.subarray(1, 4)), 'PNG');
  assert.equal(new DataView(first.buffer, first.byteOffset).getUint32(16), 320, 'image width');
});

test('Cancel stops a render part way: nothing is saved and the page says so', async () => {
  await setForm({ duration: 20, fps: 30 });
  await page.selectOption('#stim-format', 'webm');
  let saved = false;
  page.once('download', () => (saved = true));
  await page.click('#stim-render');
  await page.waitForFunction(() => document.getElementById('stim-progress').value > 0.02);
  await page.click('#stim-cancel');
  await page.waitForFunction(() => /cancelled/.test(document.getElementById('stim-status').textContent));
  assert.equal(await page.textContent('#stim-status'), 'Rendering cancelled: nothing saved.');
  assert.equal(await page.isHidden('#stim-progress'), true);
  assert.equal(saved, false);
  await setForm({ duration: 0.5 });
});

test('the preview measures the refresh rate and says when the fps does not divide it', async () => {
  await setForm({ fps: 25 });
  await page.click('#stim-preview-button');
  await page.waitForFunction(() => document.getElementById('stim-preview').dataset.frame, null, { timeout: 20_000 });
  const hz = Number(await page.getAttribute('#stim-preview', 'data-refresh-hz'));
  assert.ok(hz > 20 && hz < 500, `measured ${hz} Hz`);
  const timing = await page.textContent('#stim-timing');
  assert.match(timing, /This display refreshes at [\d.]+ Hz \(measured\)/);
  const divides = Math.abs(hz / 25 - Math.round(hz / 25)) <= 0.01 * Math.round(hz / 25);
  assert.match(timing, divides ? /25 fps divides it/ : /25 fps does not divide it/);
  await screenshot(page, '#stimuli-panel', 'stimulus-studio-preview');
  await page.click('#stim-preview-button');
  assert.deepEqual(errors, []);
});
