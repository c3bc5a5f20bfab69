// The Compare tab like a person uses it: ten demo walks dropped, analysed, one trial picked; the
// view then plays three labelled walkers (recorded, anechoic, PCA) side by side, each third of
// the view shows a figure, and the captions state each method's VAF for that trial.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, launchBrowser, openApp, clearApp, dropFiles, screenshot } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';

let server;
let browser;
before(async () => {
  server = await startServer();
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  server?.stop();
});

// Fraction of the pixels in columns [from, to) of an image brighter than the background, grid and floor lines.
function figureFraction(image, from, to) {
  let bright = 0;
  for (let y = 0; y < image.height; ++y)
    for (let x = from; x < to; ++x) {
      const i = (y * image.width + x) * 4;
      if (Math.max(image.data[i], image.data[i + 1], image.data[i + 2]) > 120) bright++;
    }
  return bright / ((to - from) * image.height);
}

test('compare view: recorded, anechoic and PCA walkers of one trial side by side with their VAF', async () => {
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('10 files: 10 loaded'), null, { timeout: 60_000 });

  await page.click('#tab-compare');
  assert.equal(await page.isDisabled('#compare-show'), true);
  assert.match(await page.textContent('#compare-empty'), /Run the analysis first/);

  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => document.body.dataset.analysisDone === '1', null, { timeout: 300_000 });
  await page.waitForFunction(() => document.body.dataset.analysis === 'idle');

  await page.click('#tab-compare');
  const choices = await page.locator('#compare-trial option').allTextContents();
  assert.equal(choices.length, 10, choices.join('\n'));
  const angry = choices.findIndex((c) => /angry/.test(c));
  await page.selectOption('#compare-trial', { index: angry });
  await page.click('#compare-show');
  await page.waitForFunction(() => document.body.dataset.loaded === 'compare', null, { timeout: 30_000 });
  assert.match(await page.evaluate(() => document.body.dataset.compare), /angry/);

  const labels = await page.locator('.actor-label').allTextContents();
  assert.equal(labels.length, 3, labels.join(' | '));
  assert.equal(labels[0], 'Recorded');
  const [, anechoic] = labels[1].match(/^Anechoic, 3 sources\nVAF ([\d.]+)%$/).map(Number);
  const [, pca] = labels[2].match(/^PCA, 3 components\nVAF ([\d.]+)%$/).map(Number);
  assert.ok(anechoic > pca, labels.join(' | '));
  const rows = await page.locator('#compare-details tbody tr').allTextContents();
  assert.equal(rows.length, 3);
  assert.match(rows[1], new RegExp(`${anechoic.toFixed(2)}%`));

  // Captions stand over three different places, left to right.
  const boxes = await page.locator('.actor-label').evaluateAll((list) => list.map((l) => l.getBoundingClientRect().x + l.getBoundingClientRect().width / 2));
  assert.ok(boxes[0] < boxes[1] && boxes[1] < boxes[2], boxes.join(', '));

  await page.waitForTimeout(300);
  const view = await screenshot(page, '#viewport', 'compare-1-three-walkers');
  const third = Math.floor(view.width / 3);
  for (let k = 0; k < 3; ++k) {
    const fraction = figureFraction(view, k * third, (k + 1) * third);
    assert.ok(fraction > 0.004, `third ${k + 1} of the view is blank (${fraction})`);
  }
  // The walkers move in sync: a later frame differs.
  await page.waitForTimeout(400);
  const later = await screenshot(page, '#viewport', 'compare-2-three-walkers-later');
  assert.notDeepEqual(Buffer.from(later.data), Buffer.from(view.data));
  await page.click('button[data-view=front]');
  await page.waitForTimeout(200);
  await screenshot(page, 'body', 'compare-3-front-view-page');
  assert.deepEqual(errors, []);
  await page.close();
});
