// What is loaded and what was derived from it, as a person meets it: the first click on "Analyse
// the walks" waits for the whole demo corpus; files opened over the demo are added to it (and
// marked) or replace it, never mixed silently; "Use your own BVH files…" takes the demo's results
// and sliders away; a failed model takes the old sliders away; results say what they came from
// and turn "out of date" (with one button to re-run) when the files in use change; exports keep a
// style value's decimals and the marker CSV follows the frames per second and cycles asked for;
// a reload restores the slider values, Fig. 1 (offered again if the reload came before it was done),
// the camera, the display mode and the open tab.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot, changedFraction } from '../support/browser.mjs';
import { walkingFigureBvh } from '../support/make-bvh.mjs';
import { loadWasm, smallDemoModelJson } from '../support/wasm.mjs';

let server;
let browser;
let wasm;
let modelText; // a small 5-style model (2 actors, 1 take) built in Node
before(async () => {
  ({ server, browser } = await startApp());
  wasm = await loadWasm();
  modelText = smallDemoModelJson(wasm);
});
after(() => stopApp({ server, browser }));

const demoFiles = (filter = () => true) => {
  const demo = { actors: 2, takes: 1 };
  return wasm.demoCorpusLayout(demo).map((t, i) => ({ t, i })).filter(({ t }) => filter(t)).map(({ i }) => wasm.generateDemoFile(demo, i));
};

async function loadModel(page, name = 'model.json') {
  await page.setInputFiles('#model-input', { name, mimeType: 'application/json', buffer: Buffer.from(modelText) });
  await page.waitForFunction((file) => document.getElementById('status').textContent === `Loaded the model ${file}`, name);
  await page.waitForFunction(() => document.querySelectorAll('#style-sliders input').length === 4);
  await page.waitForFunction(() => document.body.dataset.loaded === 'synthesis');
}

async function analyse(page) {
  const done = Number(await page.evaluate(() => document.body.dataset.analysisDone ?? 0));
  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction((n) => Number(document.body.dataset.analysisDone ?? 0) > n && document.body.dataset.analysis === 'idle', done, { timeout: 300_000 });
}

test('"Analyse the walks" clicked while the demo corpus is generated waits for all 195 walks', async () => {
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(server.url);
  // The eager visitor's click: as soon as the first walk is on screen, before the corpus is complete.
  await page.waitForFunction(() => document.body.dataset.loaded);
  const early = await page.evaluate(() => {
    const stillLoading = !document.body.dataset.session;
    document.getElementById('styles-analyse').click();
    return stillLoading;
  });
  assert.ok(early, 'the demo corpus was complete before the click: the test proves nothing');
  assert.match(await page.textContent('#analysis-status'), /Waiting for the demo walks/);
  assert.equal(await page.isDisabled('#styles-analyse'), true);
  assert.equal(await page.isDisabled('#run-analysis'), true);
  await screenshot(page, 'body', 'session-1-analyse-waits-for-demo');
  await page.waitForFunction(() => document.body.dataset.analysis === 'running', null, { timeout: 60_000 });
  assert.equal(await page.evaluate(() => document.body.dataset.analysisFiles), '195');
  await page.click('#cancel-analysis');
  await page.waitForFunction(() => document.body.dataset.analysis === 'idle', null, { timeout: 120_000 });
  assert.deepEqual(errors, []);
  await page.close();
});

test('files opened over the demo: added to it and marked, or replacing it with its results', async () => {
  const { page, errors } = await openApp(browser, server.url);
  assert.match(await page.textContent('#file-summary'), /^195 files: 195 loaded \(195 in use\)$/);
  await dropFiles(page, 'body', [{ name: 'mine.bvh', text: walkingFigureBvh({ frames: 90, fps: 30 }) }]);
  const dialog = page.getByRole('dialog', { name: 'The demo walks are loaded' });
  await dialog.waitFor();
  assert.match(await dialog.textContent(), /your 1 file do\?/);
  await screenshot(page, 'body', 'session-2-add-or-replace');
  await dialog.getByRole('button', { name: 'Add to the demo walks' }).click();
  await page.waitForFunction(() => document.body.dataset.loaded === 'mine.bvh');
  assert.equal(await page.textContent('#file-summary'), '196 files: 196 loaded (196 in use); 195 demo walks and 1 of your files');
  assert.equal(await page.textContent('#file-table tr:has-text("mine.bvh") .origin-tag'), 'yours');
  assert.equal(await page.textContent('#file-table tr:has-text("a01_neutral_1.bvh") .origin-tag'), 'demo');
  await screenshot(page, '.sidebar', 'session-3-mixed-file-list');

  // Cancel leaves everything as it was; Replace removes the demo walks.
  await dropFiles(page, 'body', [{ name: 'other.bvh', text: walkingFigureBvh({ frames: 60, fps: 30, strideDegrees: 40 }) }]);
  await dialog.getByRole('button', { name: 'Cancel' }).click();
  assert.match(await page.textContent('#file-summary'), /^196 files/);
  await dropFiles(page, 'body', [{ name: 'other.bvh', text: walkingFigureBvh({ frames: 60, fps: 30, strideDegrees: 40 }) }]);
  await dialog.getByRole('button', { name: 'Replace the demo walks' }).click();
  await page.waitForFunction(() => document.body.dataset.loaded === 'other.bvh');
  assert.equal(await page.textContent('#file-summary'), '2 files: 2 loaded (2 in use)');
  assert.equal(await page.isVisible('#demo-banner'), false);
  assert.equal(await page.locator('#file-table .origin-tag').count(), 0);
  assert.deepEqual(errors, []);
  await page.close();
});

test('"Use your own BVH files…" removes the demo, its results and the sliders', async () => {
  const { page, errors } = await openApp(browser, server.url);
  // Results of the demo (a fit stopped early still shows its results), and sliders.
  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => /Fitting the sources: .*iteration/.test(document.getElementById('analysis-status').textContent), null, { timeout: 120_000 });
  await page.click('#cancel-analysis');
  await page.waitForFunction(() => document.body.dataset.analysis === 'idle' && document.body.dataset.analysisDone, null, { timeout: 120_000 });
  assert.ok(await page.locator('#analysis-results figure.plot').count() > 0);
  assert.match(await page.textContent('#analysis-provenance .provenance-text'), /Computed from 195 demo walks with the paper's 10 flexions, 3 sources \(positive weights\), the middle cycle of each trial at 100 samples\./);
  await loadModel(page);
  assert.match(await page.textContent('#styles-provenance .provenance-text'), /Model loaded from model\.json/);

  await page.click('#tab-files');
  const chooser = page.waitForEvent('filechooser');
  await page.getByRole('button', { name: 'Use your own BVH files…' }).click();
  await chooser;
  await page.waitForFunction(() => document.getElementById('file-summary').textContent === 'No files yet.');
  assert.equal(await page.locator('#style-sliders input').count(), 0);
  assert.equal(await page.isDisabled('#export-bvh'), true);
  assert.equal(await page.isDisabled('#share-link'), true);
  assert.equal(await page.locator('#analysis-results > *').count(), 0);
  assert.equal(await page.isVisible('#analysis-provenance'), false);
  assert.equal(await page.textContent('#emotions-empty'), 'Run the analysis first (tab 2, or “Analyse the walks” on the right).');
  assert.equal(await page.isDisabled('#compare-show'), true);
  assert.equal(await page.evaluate(() => document.body.dataset.loaded), undefined);
  await screenshot(page, 'body', 'session-4-own-files-nothing-left');
  assert.deepEqual(errors, []);
  await page.close();
});

test('a failed model takes the old sliders away; results go out of date when the files change, one click re-runs', async () => {
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await loadModel(page);
  // Only neutral walks: an analysis, but no emotion to model.
  await dropFiles(page, 'body', demoFiles((t) => t.style === 'neutral'));
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('2 files: 2 loaded'));
  await analyse(page);
  assert.equal(await page.locator('#style-sliders input').count(), 0);
  assert.match(await page.textContent('#styles-empty'), /^No synthesis model: /);
  assert.equal(await page.isDisabled('#export-bvh'), true);
  assert.notEqual(await page.evaluate(() => document.body.dataset.loaded), 'synthesis');
  assert.match(await page.textContent('#analysis-provenance .provenance-text'), /^Computed from 2 of your files with the paper's 10 flexions/);
  assert.equal(await page.isVisible('#analysis-provenance .stale-note'), false);

  // One file out of use: the results say they are out of date, dimmed, with one button to re-run.
  await page.click('#tab-files');
  await page.locator('#file-table input[type=checkbox]').first().uncheck();
  await page.click('#tab-analysis');
  const note = page.locator('#analysis-provenance .stale-note');
  await note.waitFor();
  assert.match(await note.textContent(), /The files in use have changed since \(2 of your files then, 1 of your files now\): these results are out of date\./);
  assert.match(await page.getAttribute('#analysis-results', 'class'), /stale/);
  await page.click('#tab-emotions');
  assert.equal(await page.isVisible('#emotions-provenance .stale-note'), true);
  await screenshot(page, 'body', 'session-5-out-of-date');
  const done = await page.evaluate(() => Number(document.body.dataset.analysisDone));
  await page.locator('#emotions-provenance').getByRole('button', { name: 'Re-run the analysis' }).click();
  await page.waitForFunction((n) => Number(document.body.dataset.analysisDone) > n && document.body.dataset.analysis === 'idle', done, { timeout: 120_000 });
  assert.equal(await page.evaluate(() => document.body.dataset.analysisFiles), '1');
  assert.equal(await page.isVisible('#analysis-provenance .stale-note'), false);
  assert.match(await page.textContent('#analysis-provenance .provenance-text'), /^Computed from 1 of your files/);
  assert.deepEqual(errors, []);
  await page.close();
});

test('exports: a style value keeps its decimals; the marker CSV has the frames per second and cycles asked for', async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
  const { page, errors } = await openApp(context, server.url);
  await clearApp(page);
  await loadModel(page);
  await page.getByRole('slider', { name: 'angry', exact: true }).fill('1.5');
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'angry-1.50');
  const cycleSeconds = Number((await page.textContent('#motion-info')).match(/: ([\d.]+) s per cycle/)[1]);
  await page.fill('#synth-cycles', '2');
  await page.fill('#synth-fps', '60');
  const [csvDownload] = await Promise.all([page.waitForEvent('download'), page.click('#export-points')]);
  assert.equal(csvDownload.suggestedFilename(), 'synth_angry-1.50_2cycles_60fps_point-lights_side-view_in-place.csv');
  const rows = (await readFile(await csvDownload.path(), 'utf8')).trim().split('\n').slice(1).map((l) => l.split(','));
  const frames = [...new Set(rows.map((r) => Number(r[0])))];
  const times = [...new Set(rows.map((r) => Number(r[1])))];
  // Frames cover [0, 2 cycles] at 1/60 s: floor(2 x cycle x 60) + 1 of them (the cycle shown to 0.01 s).
  assert.ok(Math.abs(frames.length - (2 * cycleSeconds * 60 + 1)) <= 2, `${frames.length} frames for 2 cycles of ${cycleSeconds} s`);
  assert.ok(Math.abs(times[1] - 1 / 60) < 1e-6, `second frame at ${times[1]} s`);
  assert.ok(Math.abs(times.at(-1) - 2 * cycleSeconds) < 0.02, `last frame at ${times.at(-1)} s`);

  await page.fill('#video-seconds', '1');
  await page.selectOption('#video-size', '640x480');
  const [video] = await Promise.all([page.waitForEvent('download', { timeout: 30_000 }), page.click('#export-video')]);
  assert.equal(video.suggestedFilename(), 'synth_angry-1.50_mannequin_side_640x480_1s.webm');
  assert.deepEqual(errors, []);
  await context.close();
});

test('a reload restores the slider values, Fig. 1 (or offers it again), the camera, the display mode and the open tab', async () => {
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await dropFiles(page, 'body', demoFiles());
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('10 files: 10 loaded'));
  await analyse(page);
  // Reloaded while Fig. 1 is computed: the results come back and Fig. 1 is offered again, built from the same files.
  await page.waitForFunction(() => document.body.dataset.sweep === 'running');
  // The results are written to IndexedDB a moment after they are shown (about half a megabyte with the model).
  await page.waitForFunction(() => document.body.dataset.sessionSaved === 'true');
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session === 'restored', null, { timeout: 90_000 });
  await page.click('#tab-analysis');
  // On 10 walks the sweep is seconds long: it may have finished (and been kept) before the reload took effect.
  const compute = page.getByRole('button', { name: 'Compute Fig. 1' });
  await page.waitForFunction(() => document.body.dataset.sweep === 'done' || [...document.querySelectorAll('button')].some((b) => b.textContent === 'Compute Fig. 1'), null, { timeout: 30_000 });
  const offered = await compute.isVisible();
  console.log(offered ? 'reloaded while Fig. 1 was computed: offered again' : 'Fig. 1 was done before the reload: restored');
  if (offered) await compute.click();
  await page.waitForFunction(() => document.body.dataset.sweep === 'done', null, { timeout: 300_000 });
  assert.equal(await page.locator('#sweep-figure figure.plot').count(), 1);
  await page.getByRole('slider', { name: 'sad', exact: true }).fill('0.75');
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'sad-0.75');
  await page.getByLabel('Point lights').check();
  // Orbit the camera by dragging in the view, then pause on the first frame.
  const box = await page.locator('#viewport').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 - 150, box.y + box.height / 2 - 40, { steps: 8 });
  await page.mouse.up();
  await page.click('#tab-emotions');
  await page.click('#play');
  await page.locator('#scrubber').fill('0');
  await page.waitForTimeout(500); // the view is saved a moment after the last change
  await page.waitForFunction(() => document.body.dataset.sessionSaved === 'true');
  const before = await screenshot(page, '#viewport', 'session-6-before-reload');

  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session === 'restored', null, { timeout: 90_000 });
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'sad-0.75');
  assert.equal(await page.inputValue('#style-sliders input[data-style=sad]'), '0.75');
  assert.equal(await page.isChecked('input[name=display][value=points]'), true);
  assert.equal(await page.getAttribute('#tab-emotions', 'aria-selected'), 'true');
  assert.equal(await page.isVisible('#emotion-results figure.plot'), true);
  assert.equal(await page.evaluate(() => document.body.dataset.sweep), 'done');
  await page.click('#tab-analysis');
  assert.equal(await page.locator('#sweep-figure figure.plot').count(), 1);
  await page.click('#tab-emotions');
  await page.click('#play');
  await page.locator('#scrubber').fill('0');
  await page.waitForTimeout(300);
  const after = await screenshot(page, '#viewport', 'session-7-after-reload');
  // The same dots from the same camera; the default side view of the same frame differs clearly.
  // (The status line over the view's top 40 px says something else after the reload: left out.)
  for (const image of [before, after]) image.data.fill(0, 0, 40 * image.width * 4);
  const restored = changedFraction(before, after);
  await page.click('button[data-view="side"]');
  await page.waitForTimeout(300);
  const side = await screenshot(page, '#viewport', 'session-8-side-view');
  side.data.fill(0, 0, 40 * side.width * 4);
  const moved = changedFraction(before, side);
  assert.ok(restored < moved / 10, `after reload ${restored} of the pixels changed; the side view changes ${moved}`);
  assert.deepEqual(errors, []);
  await page.close();
});
