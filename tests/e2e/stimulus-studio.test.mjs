// The Stimuli tab in headless Chromium: a stimulus set in the form is rendered frame by frame and
// saved; the saved WebM (and MP4 where this browser encodes H.264) is parsed here and has exactly
// duration x fps frames at k / fps; the PNG zip has one image per frame; the preview measures the
// display's refresh rate and says whether the fps divides it. Small images (320x240, 0.5 s) keep it cheap.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { unzipSync, strFromU8 } from 'fflate';
import { PNG } from 'pngjs';
import validator from 'gltf-validator';
import { startApp, stopApp, openApp, screenshot, artifactsDir } from '../support/browser.mjs';
import { loadWasm, smallDemoModelJson } from '../support/wasm.mjs';
import { readWebm, readMp4 } from '../support/media-container.mjs';
import { describeFit } from '../../web/studio/refresh-rate.js';

const binary = fileURLToPath(new URL('../../build/native/anechoic', import.meta.url));
const sha256 = (bytes) => createHash('sha256').update(bytes).digest('hex');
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

test('the mannequin with its animation as GLB: one keyframe per frame, at k / fps', async () => {
  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), page.click('#stim-glb')]);
  assert.equal(download.suggestedFilename(), 'mannequin_15frames_30fps.glb');
  const glb = readFileSync(await download.path());
  assert.equal(glb.toString('latin1', 0, 4), 'glTF');
  mkdirSync(artifactsDir, { recursive: true });
  writeFileSync(join(artifactsDir, 'stimulus-mannequin.glb'), glb);  // for a look in Blender or a glTF viewer
  const jsonLength = glb.readUInt32LE(12);
  const gltf = JSON.parse(glb.toString('utf8', 20, 20 + jsonLength));
  assert.equal(gltf.animations.length, 1);
  const [animation] = gltf.animations;
  assert.equal(animation.name, 'mannequin_15frames_30fps');
  const times = new Set(animation.samplers.map((s) => s.input));
  for (const input of times) {
    const accessor = gltf.accessors[input];
    assert.equal(accessor.count, 15, 'keyframes');
    assert.equal(accessor.min[0], 0);
    assert.ok(Math.abs(accessor.max[0] - 14 / 30) < 1e-6, `last keyframe at ${accessor.max[0]} s`);
  }
  const channels = animation.channels.map((c) => c.target.path);
  assert.ok(channels.includes('rotation') && channels.includes('translation'));
  const meshes = gltf.nodes.filter((n) => n.mesh !== undefined).length;
  assert.ok(meshes >= 20, `${meshes} mesh nodes (body segments and joints)`);
  // The Khronos glTF validator finds no error (warnings and infos are listed, not fatal).
  const report = await validator.validateBytes(new Uint8Array(glb));
  const errorsFound = report.issues.messages.filter((m) => m.severity === 0);
  assert.equal(report.issues.numErrors, 0, JSON.stringify(errorsFound.slice(0, 5)));
  console.log(`# gltf-validator ${report.validatorVersion}: ${report.issues.numErrors} errors, ${report.issues.numWarnings} warnings, ` +
    `${report.issues.numInfos} infos; ${report.info?.animationCount} animation, ${report.info?.totalTriangleCount} triangles`);
});

// Frame 0 of a PNG sequence zip, decoded.
const firstFrame = (bytes) => {
  const zip = unzipSync(new Uint8Array(bytes));
  return PNG.sync.read(Buffer.from(zip[Object.keys(zip).sort()[0]]));
};
const lit = (png, i) => png.data[i] + png.data[i + 1] + png.data[i + 2] > 3 * 40;  // not the black background

test('shown as a mannequin: the dots\' camera and frame times, in the preview and the PNG frames', async () => {
  // A view that exercises the camera: perspective, turned, from above, inverted and mirrored; one
  // frame (1/30 s) at phase 0.3 keeps it cheap (every frame's body = dots is the native test's).
  // (320x240 at 30 fps, durations in s, from the tests above.)
  await setForm({ azimuthDeg: 60, elevationDeg: 15, facingDeg: 20, startPhase: 0.3, duration: 1 / 30 });
  await page.selectOption('#stim-projection', 'perspective');
  await page.check('#stim-inverted');
  await page.check('#stim-mirrored');
  const dots = firstFrame((await renderAndSave('png')).bytes);
  await page.check('#stim-spatialScramble');
  await page.selectOption('#stim-display', 'mannequin');
  // The dot-only manipulations are switched off and disabled with the mannequin, and the page says why.
  assert.equal(await page.isChecked('#stim-spatialScramble'), false);
  assert.equal(await page.isDisabled('#stim-noiseDots'), true);
  assert.match(await page.textContent('#stim-display-note'), /manipulations of dots only/);
  const { name, bytes } = await renderAndSave('png');
  assert.equal(name, 'stimulus_1frames_30fps_png.zip', 'the same frames and rate');
  const body = firstFrame(bytes);
  writeFileSync(join(artifactsDir, 'stimulus-mannequin-frame0.png'), PNG.sync.write(body));
  writeFileSync(join(artifactsDir, 'stimulus-dots-frame0.png'), PNG.sync.write(dots));
  // Every dot pixel of the dots' frame 0 is covered by the body in the mannequin's frame 0, and the
  // body is much more than dots, inside the dots' box widened by a body's thickness.
  let dotPixels = 0;
  let covered = 0;
  let bodyPixels = 0;
  let outside = 0;
  const box = { x0: Infinity, x1: -Infinity, y0: Infinity, y1: -Infinity };
  for (let y = 0; y < dots.height; y++) {
    for (let x = 0; x < dots.width; x++) {
      const i = (y * dots.width + x) * 4;
      if (!lit(dots, i)) continue;
      dotPixels++;
      covered += lit(body, i);
      Object.assign(box, { x0: Math.min(box.x0, x), x1: Math.max(box.x1, x), y0: Math.min(box.y0, y), y1: Math.max(box.y1, y) });
    }
  }
  const margin = 0.15 * (box.y1 - box.y0);
  for (let y = 0; y < body.height; y++) {
    for (let x = 0; x < body.width; x++) {
      if (!lit(body, (y * body.width + x) * 4)) continue;
      bodyPixels++;
      outside += x < box.x0 - margin || x > box.x1 + margin || y < box.y0 - margin || y > box.y1 + margin;
    }
  }
  assert.ok(dotPixels > 100, `${dotPixels} dot pixels`);
  assert.ok(covered >= 0.97 * dotPixels, `${covered} of ${dotPixels} dot pixels under the body`);
  assert.ok(bodyPixels > 3 * dotPixels, `${bodyPixels} body pixels, ${dotPixels} dot pixels`);
  assert.ok(outside <= 0.01 * bodyPixels, `${outside} of ${bodyPixels} body pixels outside the dots' box`);
  console.log(`# mannequin frame 0: ${covered}/${dotPixels} dot pixels covered, ${bodyPixels} body pixels, ${outside} outside`);

  // The preview: the mannequin's joints through its three.js camera land on the core's dots.
  await page.click('#stim-preview-button');
  await page.waitForFunction(() => document.getElementById('stim-preview').dataset.registrationPx, null, { timeout: 20_000 });
  const registration = Number(await page.getAttribute('#stim-preview', 'data-registration-px'));
  assert.ok(registration < 1, `joints ${registration} px from the dots`);
  await page.waitForFunction(() => /land within/.test(document.getElementById('stim-status').textContent));
  assert.match(await page.textContent('#stim-status'), /^Preview: 1 frames at 30 fps, a mannequin \(\d+ joints\), 320×240 px/);
  await page.click('#stim-preview-button');
  // Back to the dots' view for the tests below.
  await page.selectOption('#stim-display', 'dots');
  await page.selectOption('#stim-projection', 'orthographic');
  await page.uncheck('#stim-inverted');
  await page.uncheck('#stim-mirrored');
  await setForm({ azimuthDeg: 90, elevationDeg: 0, facingDeg: 0, startPhase: 0, duration: 0.5 });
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

test('a 12-stimulus set from the design table: one zip, regenerated by the CLI and by the page with equal CSV SHA-256', async (t) => {
  await page.uncheck('#stim-use-sliders');
  await setForm({ width: 320, height: 240, duration: 1, fps: 30, seed: 11, walkerHeight: 300, dotSize: 6 });
  await page.selectOption('#stim-durationUnit', 's');
  await page.selectOption('#stim-dotSet', 'troje15');
  const factors = [['angry', 'style.angry', '0, 0.5, 1'], ['view', 'azimuthDeg', '0, 90'], ['manipulation', '',
    '[{"inverted": true, "noiseDots": 10}, {"spatialScramble": true, "phaseScramble": true, "lifetimeDots": 6, "lifetimeFrames": 4}]']];
  for (const [i, [name, parameter, levels]] of factors.entries()) {
    await page.click('#stim-add-factor');
    await page.fill(`[aria-label="factor ${i + 1} name"]`, name);
    await page.selectOption(`[aria-label="factor ${i + 1} parameter"]`, parameter);
    await page.fill(`[aria-label="factor ${i + 1} levels"]`, levels);
    await page.dispatchEvent(`[aria-label="factor ${i + 1} levels"]`, 'change');
  }
  await page.waitForFunction(() => document.getElementById('stim-set-count').dataset.count === '12');
  await page.selectOption('#stim-set-video', 'webm');
  await page.click('#stim-estimate');
  await page.waitForFunction(() => /about/.test(document.getElementById('stim-set-count').textContent));
  assert.match(await page.textContent('#stim-set-count'), /^12 stimuli, about [\d.]+ MB \(estimated from s001, made now: 30 frames/);

  const [download] = await Promise.all([page.waitForEvent('download', { timeout: 120_000 }), page.click('#stim-make-set')]);
  assert.equal(download.suggestedFilename(), 'stimuli_12.zip');
  const zip = unzipSync(new Uint8Array(readFileSync(await download.path())));
  const ids = Array.from({ length: 12 }, (_, i) => `s${String(i + 1).padStart(3, '0')}`);
  assert.deepEqual(Object.keys(zip).sort(), [...ids.flatMap((id) => [`${id}.bvh`, `${id}.csv`, `${id}_30frames_30fps.webm`]),
    'design.json', 'manifest.csv', 'manifest.json', 'media.csv', 'model.json'].sort());
  const manifest = JSON.parse(strFromU8(zip['manifest.json']));
  assert.equal(manifest.stimuli.length, 12);
  assert.equal(manifest.model.sha256, sha256(zip['model.json']));
  for (const st of manifest.stimuli) assert.equal(sha256(zip[`${st.id}.csv`]), st.sha256.csv, `${st.id}: the zip's CSV is the manifest's`);
  const webm = readWebm(zip['s012_30frames_30fps.webm']);
  assert.equal(webm.frames.length, 30);
  assert.equal(strFromU8(zip['media.csv']).trim().split('\n').length, 13);
  assert.match(await page.textContent('#stim-status'), /^Saved stimuli_12\.zip: 12 stimuli made in [\d.]+ s\.$/);
  console.log(`# the 12-stimulus set (320x240 WebM, 30 frames each): ${JSON.parse(await page.getAttribute('#stimuli-panel', 'data-last-set')).seconds.toFixed(1)} s`);
  await screenshot(page, '#stimuli-panel', 'stimulus-studio-set');

  // The CLI regenerates the set from the page's manifest and model: every CSV byte-equal.
  if (!existsSync(binary)) t.diagnostic(`native CLI not built at ${binary}: the CLI half is skipped`);
  else {
    const dir = mkdtempSync(join(tmpdir(), 'anechoic-studio-'));
    try {
      writeFileSync(join(dir, 'manifest.json'), zip['manifest.json']);
      writeFileSync(join(dir, 'model.json'), zip['model.json']);
      const r = spawnSync(binary, ['stimuli', join(dir, 'manifest.json'), '--model', join(dir, 'model.json'), '--out', join(dir, 'cli')], { encoding: 'utf8' });
      assert.equal(r.status, 0, r.stderr);
      assert.match(r.stdout, /12 of 12 CSV SHA-256 equal to the manifest's/);
      for (const id of ids) assert.equal(sha256(readFileSync(join(dir, 'cli', `${id}.csv`))), sha256(zip[`${id}.csv`]), `${id}.csv`);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  }

  // Opening the set's zip in the page makes every stimulus again (no video this time) and compares.
  await page.selectOption('#stim-set-video', '');
  const [again] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }),
    page.setInputFiles('#stim-manifest-input', { name: 'stimuli_12.zip', mimeType: 'application/zip', buffer: readFileSync(await download.path()) })]);
  await page.waitForFunction(() => document.getElementById('stim-manifest-status').dataset.equal);
  assert.match(await page.textContent('#stim-manifest-status'), /12 of 12 CSV SHA-256 equal to the manifest's\.$/);
  const regenerated = unzipSync(new Uint8Array(readFileSync(await again.path())));
  for (const id of ids) assert.equal(sha256(regenerated[`${id}.csv`]), sha256(zip[`${id}.csv`]), `${id}.csv regenerated in the page`);
  assert.match(await page.textContent('#stim-model'), /^Model: model\.json from the manifest/);

  // Untrusted manifests are refused with the reason; the model in use stays.
  const modelLine = await page.textContent('#stim-model');
  const open = async (files) => {
    await page.evaluate(() => (document.getElementById('stim-manifest-status').textContent = ''));
    await page.setInputFiles('#stim-manifest-input', files.map(([name, text]) => ({ name, mimeType: 'application/json', buffer: Buffer.from(text) })));
    await page.waitForFunction(() => /^Refused/.test(document.getElementById('stim-manifest-status').textContent));
    return page.textContent('#stim-manifest-status');
  };
  const model = strFromU8(zip['model.json']);
  assert.match(await open([['manifest.json', JSON.stringify({ ...manifest, version: 9 })], ['model.json', model]]), /version 9, made by a newer Anechoic Lab/);
  assert.match(await open([['manifest.json', '{"format": "anechoic-lab-stimuli",'], ['model.json', model]]), /not valid JSON/);
  assert.match(await open([['manifest.json', JSON.stringify(manifest)], ['model.json', `${model} `]]), /the model file is not the one this manifest was made with/);
  assert.match(await open([['manifest.json', JSON.stringify(manifest)]]), /the model file is missing/);
  assert.equal(await page.textContent('#stim-model'), modelLine);
});

test('the preview measures the refresh rate and says when the fps does not divide it', async () => {
  await setForm({ fps: 25 });
  await page.click('#stim-preview-button');
  await page.waitForFunction(() => document.getElementById('stim-preview').dataset.frame, null, { timeout: 20_000 });
  // Headless Chromium draws at 60 Hz on an idle machine, slower on a loaded one: the sentence follows the measured rate.
  const hz = Number(await page.getAttribute('#stim-preview', 'data-refresh-hz'));
  assert.ok(hz > 1 && hz < 1000, `measured ${hz} Hz`);
  const timing = await page.textContent('#stim-timing');
  assert.equal(timing, describeFit(25, hz));
  assert.match(timing, new RegExp(`^This display refreshes at ${hz.toFixed(1)} Hz \\(measured\\): 25 fps `));
  if (Math.abs(hz - 60) < 1) assert.match(timing, /25 fps does not divide it \(2\.\d\d refreshes per frame\)/);
  await screenshot(page, '#stimuli-panel', 'stimulus-studio-preview');
  await page.click('#stim-preview-button');
  assert.deepEqual(errors, []);
});
