// The main workflow on the built-in demo corpus: open, analyse, read the emotion features;
// the page talks to no other origin; a skeleton with unknown joint names gets its roles mapped.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot, changedFraction } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';
import { fromTypedJson } from '../../web/typed-json.js';

let server;
let browser;
before(async () => ({ server, browser } = await startApp()));
after(() => stopApp({ server, browser }));

test('demo corpus → analysis → emotion features, with no request to another origin', async () => {
  const response = await fetch(server.url);
  assert.match(response.headers.get('content-security-policy'), /default-src 'self'/);
  assert.equal(response.headers.get('cross-origin-opener-policy'), 'same-origin');

  // The walker plays (no reduced-motion preference) until it has been seen moving during the fit.
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true, reducedMotion: 'no-preference' });
  const page = await context.newPage();
  const foreign = [];
  page.on('request', (request) => {
    const url = request.url();
    if (!url.startsWith(server.url) && !/^(data|blob):/.test(url)) foreign.push(url);
  });
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(server.url);
  await page.waitForFunction(() => document.body.dataset.session === 'new', null, { timeout: 90_000 });
  assert.match(await page.textContent('#file-summary'), /^195 files: 195 loaded \(195 in use\)$/);
  assert.equal(await page.evaluate(() => document.body.dataset.loaded), 'a01_neutral_1.bvh');
  assert.equal(await page.isVisible('#demo-banner'), true);
  await screenshot(page, 'body', 'workflow-1-demo-opened');

  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => document.body.dataset.analysis === 'running', null, { timeout: 10_000 })
    .catch(async () => assert.fail(`the analysis did not start: ${await page.textContent('#analysis-status')}`));
  // The page stays responsive while the worker fits: the walker keeps moving.
  const a = await screenshot(page, '#viewport', 'workflow-2-during-fit-a');
  await page.waitForTimeout(500);
  const b = await screenshot(page, '#viewport', 'workflow-2-during-fit-b');
  assert.ok(changedFraction(a, b) > 0.0005, 'the avatar froze during the fit');
  await page.click('#play'); // pause: the rest needs no frames drawn, and only the slider may change the picture
  await page.waitForFunction(() => document.body.dataset.analysis === 'idle', null, { timeout: 300_000 });
  const summary = await page.textContent('#analysis-results .summary');
  const [, anechoic, pca] = summary.match(/anechoic ([\d.]+)% .* PCA ([\d.]+)%/).map(Number);
  assert.ok(anechoic > pca, summary);
  assert.ok(anechoic > 97, summary);
  // The fit's three plots (Fig. 1 is drawn above them point by point as its cells finish).
  assert.equal(await page.locator('#analysis-results figure.plot:not(#sweep-figure figure.plot)').count(), 3);
  await screenshot(page, 'body', 'workflow-3-analysed');
  // This live run is the demo's default analysis: the one shipped with the page (dist/demo-analysis.json,
  // computed at build time under Node) must be the same to the bit. The page cached its live result by the same key.
  const shipped = fromTypedJson(await readFile(new URL('../../dist/demo-analysis.json', import.meta.url), 'utf8'));
  const cached = await page.waitForFunction((key) => new Promise((resolve) => {
    const open = indexedDB.open('anechoic-lab-analyses');
    open.onsuccess = () => {
      const get = open.result.transaction('analyses').objectStore('analyses').get(`analysis:${key}`);
      get.onsuccess = () => resolve(get.result ? { vaf: get.result.summary.separation.vaf, weights: Array.from(get.result.summary.separation.weights.data), modelText: get.result.modelText } : null);
      get.onerror = () => resolve(null);
    };
    open.onerror = () => resolve(null);
  }), shipped.key, { timeout: 30_000 }).then((handle) => handle.jsonValue());
  assert.equal(cached.vaf, shipped.summary.separation.vaf);
  assert.deepEqual(cached.weights, Array.from(shipped.summary.separation.weights.data));
  assert.equal(cached.modelText, shipped.modelText, 'the live model differs from the shipped one');

  // The Method setting redraws the same fit's results for PCA / FastICA (no refit) and back.
  const sourcesPlot = '#analysis-results figure.plot:has(figcaption:text-matches("^Source signals")) svg >> nth=-1';
  const anechoicSources = await screenshot(page, sourcesPlot, 'workflow-3a-sources-anechoic');
  const analysedCount = await page.evaluate(() => document.body.dataset.analysisDone);
  await page.selectOption('#set-method', 'pca');
  const pcaSummary = await page.textContent('#analysis-results .summary');
  const [, pcaShown, anechoicShown] = pcaSummary.match(/: PCA ([\d.]+)% of the variance with 3 sources, anechoic ([\d.]+)%/) ?? [];
  assert.equal(Number(pcaShown), pca, pcaSummary);
  assert.equal(Number(anechoicShown), anechoic, pcaSummary);
  assert.match(await page.textContent('#delays-note'), /PCA is a synchronous model.*no delays/);
  assert.equal(await page.locator('#analysis-results figure.plot:has(figcaption:text-matches("^Delays"))').count(), 0);
  assert.equal(await page.textContent('#analysis-results figure.plot:has(figcaption:text-matches("^Mean weights")) figcaption'), 'Mean weights (PCA)');
  const pcaSources = await screenshot(page, sourcesPlot, 'workflow-3b-sources-pca');
  assert.ok(changedFraction(anechoicSources, pcaSources) > 0.01, 'the PCA sources look like the anechoic ones');
  const [pcaCsv] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'CSV of Source signals (PCA)' }).click()]);
  assert.equal(pcaCsv.suggestedFilename(), 'sources_pca_paper_n3.csv');
  await page.selectOption('#set-method', 'fastica');
  // FastICA with least-squares weights spans PCA's subspace: the same VAF, other sources.
  assert.match(await page.textContent('#analysis-results .summary'), new RegExp(`: FastICA ${pcaShown.replace('.', '\\.')}% of the variance`));
  const icaSources = await screenshot(page, sourcesPlot, 'workflow-3c-sources-fastica');
  assert.ok(changedFraction(pcaSources, icaSources) > 0.01, 'the FastICA sources look like the PCA ones');
  await page.selectOption('#set-method', 'anechoic');
  assert.equal(await page.textContent('#analysis-results .summary'), summary);
  assert.equal(await page.locator('#delays-note').count(), 0);
  assert.equal(await page.locator('#analysis-results figure.plot:has(figcaption:text-matches("^Delays"))').count(), 1);
  // The same picture again, up to anti-aliasing (the Fig. 1 note above may move it by a fraction of a pixel):
  // measured 0.7% of pixels, against 13-14% between methods.
  assert.ok(changedFraction(anechoicSources, await screenshot(page, sourcesPlot, 'workflow-3d-sources-anechoic-again')) < 0.03);
  assert.equal(await page.evaluate(() => document.body.dataset.analysisDone), analysedCount, 'switching the method refitted');

  await page.click('#tab-emotions');
  const words = await page.locator('.feature-words li').allTextContents();
  assert.ok(words.some((w) => /^angry: /.test(w)), words.join('\n'));
  assert.ok(words.some((w) => /^sad: .*shoulder_[lr]\.flexion amplitude -/.test(w)), words.join('\n'));
  const heat = await screenshot(page, '#emotion-results figure.plot', 'workflow-4-emotions');
  // Strongest regularisation: everything exactly zero, the heat map empties.
  await page.locator('#gamma').fill('0');
  assert.match(await page.textContent('label[for=gamma]'), / 0 non-zero/);
  const sparse = await screenshot(page, '#emotion-results figure.plot', 'workflow-5-emotions-gamma-max');
  assert.ok(changedFraction(heat, sparse) > 0.01, 'moving gamma did not change the heat map');

  // Sliders: one per non-neutral style; angry = 1 changes the walker within a frame or two.
  await page.waitForFunction(() => document.body.dataset.loaded === 'synthesis');
  const styles = await page.locator('#style-sliders input[type=range]').evaluateAll((inputs) => inputs.map((i) => i.dataset.style));
  assert.deepEqual([...styles].sort(), ['angry', 'fearful', 'happy', 'sad']);
  assert.equal(await page.getAttribute('#play', 'aria-pressed'), 'false', 'the walker plays again after the analysis');
  const neutral = await screenshot(page, '#viewport', 'workflow-6-synth-neutral');
  const angry = page.locator('#style-sliders input[data-style=angry]');
  await angry.fill('1');
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'angry-1.00');
  await page.waitForTimeout(100);
  const angryShot = await screenshot(page, '#viewport', 'workflow-7-synth-angry');
  assert.ok(changedFraction(neutral, angryShot) > 0.002, 'the angry slider did not change the avatar');

  // Export the angry walk as BVH and load it back as a file.
  await page.fill('#synth-cycles', '3');
  const [bvhDownload] = await Promise.all([page.waitForEvent('download'), page.click('#export-bvh')]);
  assert.match(bvhDownload.suggestedFilename(), /^synth_angry-1\.00_3cycles_60fps_plausibility-(green|amber|red)\.bvh$/);
  const bvhText = await readFile(await bvhDownload.path(), 'utf8');
  assert.match(bvhText, /^HIERARCHY/);
  await page.click('#tab-files');
  await dropFiles(page, 'body', [{ name: 'synth_angry.bvh', text: bvhText }]);
  // Over the demo walks the page asks whether to replace them or add to them.
  await page.getByRole('dialog', { name: 'The demo walks are loaded' }).getByRole('button', { name: 'Add to the demo walks' }).click();
  await page.waitForFunction(() => document.body.dataset.loaded === 'synth_angry.bvh');
  assert.match(await page.textContent('#motion-info'), /synth_angry\.bvh: \d+ joints, \d+ frames, 60\.00 fps/);

  // Export the model, then load it back: the sliders return.
  const [modelDownload] = await Promise.all([page.waitForEvent('download'), page.click('#export-model')]);
  assert.match(modelDownload.suggestedFilename(), /^anechoic-model_5-styles\.json$/);
  const modelText = await readFile(await modelDownload.path(), 'utf8');
  assert.equal(JSON.parse(modelText).format, 'anechoic-lab-model');
  await page.setInputFiles('#model-input', { name: 'model.json', mimeType: 'application/json', buffer: Buffer.from(modelText) });
  await page.waitForFunction(() => document.body.dataset.loaded === 'synthesis');

  // Fig. 1, computed in the background meanwhile, drawn cell by cell: PCA for every n, then n = 1 of the
  // other three methods. (The whole 195-walk sweep takes minutes of CPU; the pool's rows are checked
  // against the core's on 10 walks in instant.test.mjs.)
  await page.click('#tab-analysis');
  await page.waitForFunction(() => Number(document.body.dataset.sweepCells ?? 0) >= 4, null, { timeout: 300_000 });
  assert.equal(await page.locator('#analysis-results figure.plot').count(), 4);
  await screenshot(page, '#sweep-figure', 'workflow-8-vaf-vs-sources');

  // A share link opens the same stimulus in a fresh page with no data loaded.
  await angry.fill('0.5');
  await page.locator('#style-sliders input[data-style=sad]').fill('0.75');
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'angry-0.50_sad-0.75');
  await page.click('#share-link');
  await page.waitForFunction(() => document.getElementById('share-output').dataset.link);
  const link = await page.locator('#share-output').getAttribute('data-link');
  assert.ok(link.startsWith(`${server.url}#share=`));
  const shared = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  await shared.goto(link);
  await shared.waitForFunction(() => document.body.dataset.session === 'shared', null, { timeout: 60_000 });
  await shared.waitForFunction(() => document.body.dataset.synthStyles === 'angry-0.50_sad-0.75');
  assert.equal(await shared.inputValue('#style-sliders input[data-style=sad]'), '0.75');
  await screenshot(shared, 'body', 'workflow-9-shared-link');
  await shared.close();

  // Reload: files, settings and results are still there.
  const sweepDone = await page.evaluate(() => document.body.dataset.sweep === 'done');
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session === 'restored', null, { timeout: 90_000 });
  assert.match(await page.textContent('#file-summary'), /^196 files/);
  await page.waitForFunction(() => document.querySelectorAll('#style-sliders input').length === 4);
  // The three result plots, and Fig. 1 if it was done (kept with the results, not recomputed). An
  // unfinished one is not offered again: the files changed since (session-state.test.mjs reloads a done one).
  assert.equal(await page.locator('#analysis-results figure.plot').count(), sweepDone ? 4 : 3);
  assert.equal(await page.locator('#compute-sweep').count(), 0);
  // The analysis was of the 195 demo walks; one file was added since: out of date, one click re-runs.
  assert.match(await page.textContent('#analysis-provenance .stale-note'), /195 demo walks then, 195 demo walks \+ 1 of your files now/);
  assert.deepEqual(foreign, []);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a skeleton whose arms have unknown names gets them mapped in the role editor', async () => {
  const wasm = await loadWasm();
  const { name, text } = wasm.generateDemoFile({ actors: 1, takes: 1 }, 0);
  const renamed = text.replace(/\bLeftArm\b/g, 'Bone17').replace(/\bLeftForeArm\b/g, 'Bone18');
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await dropFiles(page, 'body', [{ name: `renamed_${name}`, text: renamed }]);
  const mapButton = page.getByRole('button', { name: `map the joints of renamed_${name}` });
  await mapButton.waitFor();
  assert.equal(await mapButton.textContent(), 'Map joints…');
  await mapButton.click();
  const notFound = (await page.locator('.role-fields label').allTextContents()).filter((t) => t.endsWith('not found'));
  assert.ok(notFound.length >= 1, 'the editor marks no role as not found');
  await page.selectOption('#role-shoulder_l', 'Bone17');
  await page.selectOption('#role-elbow_l', 'Bone18');
  await page.click('#role-dialog button[value=save]');
  await page.getByRole('button', { name: `map the joints of renamed_${name}` }).filter({ hasText: 'Roles edited' }).waitFor();
  assert.deepEqual(errors, []);
  await page.close();
});
