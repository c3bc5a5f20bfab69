// Validation on new actors in the page (issue 17 item 5), on 15 demo walks (3 actors x 5 styles):
// under Fig. 1 a button has the worker pool (a worker per core while the walker is paused) leave
// each actor out in turn, cell by cell; Fig. 1 then carries the held-out
// VAF per n beside the in-sample curves and states the chosen n; the Emotions tab shows how well
// the styles are told apart on new actors (confusion matrix, accuracy, chance).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot, smallPlotText } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';

let server;
let browser;
before(async () => ({ server, browser } = await startApp()));
after(() => stopApp({ server, browser }));

test('held-out VAF per n in Fig. 1, the chosen n on the plot, the style confusion in the Emotions tab', async () => {
  const wasm = await loadWasm();
  const demo = { actors: 3, takes: 1 };
  const files = wasm.demoCorpusLayout(demo).map((_, i) => wasm.generateDemoFile(demo, i));
  const context = await browser.newContext({ acceptDownloads: true });
  const { page, errors } = await openApp(context, server.url);
  await clearApp(page);
  await dropFiles(page, 'body', files);
  await page.waitForFunction(() => /^15 files: 15 loaded/.test(document.getElementById('file-summary').textContent), null, { timeout: 60_000 });
  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => document.body.dataset.sweep === 'done', null, { timeout: 600_000 });
  // With the walker paused (it needs no core) the validation's cells go to a worker per core.
  if ((await page.textContent('#play')) === 'Pause') await page.click('#play');
  await page.getByRole('button', { name: 'Held-out VAF on new actors' }).click();
  await page.waitForFunction(() => /Held-out VAF \(each actor left out in turn\): \d+ of 68 fits on [12] workers?…/.test(document.getElementById('validation-note').textContent),
    null, { timeout: 120_000 });
  await page.waitForFunction(() => !['running', undefined].includes(document.body.dataset.validation), null, { timeout: 900_000 });
  assert.equal(await page.evaluate(() => document.body.dataset.validation), 'done', await page.textContent('#sweep-figure'));
  assert.equal(Number(await page.evaluate(() => document.body.dataset.validationWorkers)),
    await page.evaluate(() => Math.min(16, navigator.hardwareConcurrency)), 'a worker per core took cells');

  const figure = '#sweep-figure figure.plot';
  const [download] = await Promise.all([page.waitForEvent('download'), page.getByRole('button', { name: 'CSV of Explained variance vs number of sources (Fig. 1)' }).click()]);
  const lines = (await readFile(await download.path(), 'utf8')).trim().split('\n');
  // CSV fields, a quoted one ("anechoic, positive") kept whole.
  const fields = (line) => line.split(/,(?=(?:[^"]*"[^"]*")*[^"]*$)/).map((v) => v.replace(/^"|"$/g, ''));
  const header = fields(lines[0]);
  const rows = lines.slice(1).map((l) => Object.fromEntries(fields(l).map((v, i) => [header[i], v])));
  const vaf = (method, n, fit) => Number(rows.find((r) => r.method === method && Number(r.sources) === n && r.fit === fit)?.vaf);
  for (let n = 1; n <= 8; ++n) {
    // PCA's held-out projection and FastICA's least-squares weights on fixed sources span one subspace.
    assert.ok(Math.abs(vaf('PCA', n, 'held-out actor') - vaf('FastICA', n, 'held-out actor')) < 1e-6, `n = ${n}`);
  }
  const anechoic = rows.some((r) => r.method === 'anechoic, positive' && r.fit === 'held-out actor') ? 'anechoic, positive' : 'anechoic';
  const heldOut3 = vaf(anechoic, 3, 'held-out actor');
  assert.ok(heldOut3 > 0.9 && heldOut3 <= vaf(anechoic, 3, 'in-sample') + 0.01, `${anechoic} at n = 3: held out ${heldOut3}, in-sample ${vaf(anechoic, 3, 'in-sample')}`);
  // Drawn: dotted held-out lines beside the in-sample ones, the chosen n as a rule with its words.
  assert.ok(await page.locator(`${figure} svg g[aria-label=line] path`).count() >= 7);
  const texts = await page.locator(`${figure} svg text`).allTextContents();
  assert.ok(texts.some((t) => /^n = [1-8] chosen$/.test(t)), texts.join(' | '));
  assert.match(await page.textContent(`${figure} .help`), /The dashed rule: .*n = [1-8]/);
  assert.match(await page.textContent(`${figure} .help`), /held out — the sources learned without one actor/);
  await screenshot(page, figure, 'validation-1-fig1-held-out');

  await page.click('#tab-emotions');
  const confusion = '#validation-results figure.plot';
  const caption = await page.textContent(`${confusion} figcaption`);
  const [, accuracy, chance] = caption.match(/accuracy (\d+)%, chance (\d+)%$/).map(Number);
  assert.equal(chance, 20, caption); // five styles, one trial each per actor
  assert.ok(accuracy > chance, caption);
  assert.equal(await page.locator(`${confusion} svg g[aria-label=cell] rect`).count(), 25);
  const counts = (await page.locator(`${confusion} svg g[aria-label=text] text`).allTextContents()).map(Number);
  assert.equal(counts.reduce((a, b) => a + b, 0), 15);
  await screenshot(page, confusion, 'validation-2-confusion');
  assert.deepEqual(await smallPlotText(page, confusion), [], 'confusion matrix text under 14 px');
  assert.deepEqual(errors, []);
  await context.close();
});
