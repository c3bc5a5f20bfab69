// Real recordings (../shared/data, skipped when absent): four Bandai walks, Bandai's 31-frame
// clip that is not a walk, and a broken file are dropped together. The walks are listed with
// their gait cycles, the short clip with the reason it has none, the broken file with its
// line and column; the analysis runs on the walks and the compare view shows three walkers.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot } from '../support/browser.mjs';
import { sharedData } from '../support/wasm.mjs';

const bandai = join(sharedData, 'bandai-d1-walk');
const broken = join(sharedData, 'bvh-edge/synthetic/synthetic_missing_motion.bvh');
const walks = ['normal_001', 'angry_001', 'sad_001', 'happy_001'].map((s) => `dataset-1_walk_${s}.bvh`);
const notAWalk = 'dataset-1_walk_normal_002.bvh';
const absent = [...walks, notAWalk].map((f) => join(bandai, f)).concat(broken).filter((p) => !existsSync(p));
const skip = absent.length ? `real data not found (${absent[0]}): ../shared/data is absent` : false;

let server;
let browser;
before(async () => {
  if (!skip) ({ server, browser } = await startApp());
});
after(() => stopApp({ server, browser }));

const brightFraction = (image) => {
  let bright = 0;
  for (let i = 0; i < image.data.length; i += 4) if (Math.max(image.data[i], image.data[i + 1], image.data[i + 2]) > 120) bright++;
  return bright / (image.width * image.height);
};

test('Bandai walks with a non-walk and a broken file: cycles listed, analysed, compared', { skip }, async () => {
  const files = [...walks, notAWalk].map((name) => ({ name, text: readFileSync(join(bandai, name), 'utf8') }));
  files.push({ name: 'broken.bvh', text: readFileSync(broken, 'utf8') });
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => /^6 files: 5 loaded/.test(document.getElementById('file-summary').textContent), null, { timeout: 60_000 });
  assert.match(await page.textContent('#file-table .diagnostic.error'), /^broken\.bvh:\d+:\d+: error:/);
  await page.waitForFunction(() => [...document.querySelectorAll('#file-table td.cycles')].every((c) => c.textContent !== '…'), null, { timeout: 60_000 });
  const cycles = await page.locator('#file-table td.cycles').allTextContents();
  for (const c of cycles.slice(0, 4)) assert.ok(Number(c) >= 2, cycles.join(', '));
  assert.equal(cycles[4], 'none');
  assert.equal(cycles[5], '—');
  assert.match(await page.textContent('#file-table .diagnostic.warning'), /^dataset-1_walk_normal_002\.bvh: no usable gait cycle: /);
  const walker = await screenshot(page, '#viewport', 'real-1-bandai-walker');
  assert.ok(brightFraction(walker) > 0.003, 'the first walk is not drawn');
  await screenshot(page, 'body', 'real-2-bandai-file-list');

  // The clip is one exact loop: with "use looping clips" it counts as one cycle, and not without.
  await page.click('#tab-analysis');
  await page.check('#set-loops');
  await page.waitForFunction(() => document.querySelectorAll('#file-table td.cycles')[4].textContent === '1', null, { timeout: 30_000 });
  await page.uncheck('#set-loops');
  await page.waitForFunction(() => document.querySelectorAll('#file-table td.cycles')[4].textContent === 'none', null, { timeout: 30_000 });

  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => document.body.dataset.analysisDone === '1', null, { timeout: 300_000 });
  const summary = await page.textContent('#analysis-results .summary');
  const [, anechoic, pca] = summary.match(/anechoic ([\d.]+)% .* PCA ([\d.]+)%/).map(Number);
  assert.ok(anechoic > pca, summary);
  await screenshot(page, 'body', 'real-3-bandai-analysed');

  await page.click('#tab-compare');
  assert.equal(await page.locator('#compare-trial option').count(), 4);
  await page.selectOption('#compare-trial', { index: 1 });
  await page.click('#compare-show');
  await page.waitForFunction(() => document.body.dataset.loaded === 'compare', null, { timeout: 30_000 });
  await page.click('#play');
  await page.waitForTimeout(200);
  const view = await screenshot(page, '#viewport', 'real-4-bandai-compare');
  const third = Math.floor(view.width / 3);
  for (let k = 0; k < 3; ++k) {
    let bright = 0;
    for (let y = 0; y < view.height; ++y)
      for (let x = k * third; x < (k + 1) * third; ++x) {
        const i = (y * view.width + x) * 4;
        if (Math.max(view.data[i], view.data[i + 1], view.data[i + 2]) > 120) bright++;
      }
    assert.ok(bright / (third * view.height) > 0.003, `third ${k + 1} of the compare view is blank`);
  }
  assert.deepEqual(await page.locator('.actor-label').count(), 3);
  assert.deepEqual(errors, []);
  await page.close();
});
