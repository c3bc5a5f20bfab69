// The plausibility readout under the style sliders (issue #15, item 4), on the small demo model
// opened from a share link: it shows the grade and reason the core computes for the viewer's
// cycle (checked against the same wasm call made here in Node), follows a slider move, and the
// saved BVH's name carries the saved walk's grade.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, stopApp, screenshot } from '../support/browser.mjs';
import { loadWasm, smallDemoModelJson } from '../support/wasm.mjs';
import { makeShareLink, readShareLink } from '../../web/exports/share-link.js';

let server;
let browser;
let link;
let synthesizer;
before(async () => {
  ({ server, browser } = await startApp());
  const wasm = await loadWasm();
  link = makeShareLink({ model: smallDemoModelJson(wasm), styles: { angry: 0.5 }, view: {} }, server.url);
  // The model as the page gets it from the link (packed numbers are rounded).
  synthesizer = wasm.synthesizerFromJson(readShareLink(new URL(link).hash).model);
});
after(() => {
  synthesizer?.delete();
  return stopApp({ server, browser });
});

const valuesOf = (named) => synthesizer.styles().map((s) => named[s] ?? 0);
// What the page's worker computes for the viewer (90 frames per cycle, synthesis-panel.js).
const viewerReport = (named) => JSON.parse(synthesizer.reportedCycle(valuesOf(named), 90).report);

test('the plausibility readout follows the sliders; the saved BVH names its grade', async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(link);
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'angry-0.50', null, { timeout: 60_000 });
  const readout = page.getByRole('region', { name: 'Emotional style' }).locator('#plausibility');
  await readout.waitFor({ state: 'visible' });

  for (const [named, tag] of [[{ angry: 0.5 }, null], [{ angry: 2 }, 'angry-2.00']]) {
    if (tag) {
      await page.getByRole('slider', { name: 'angry', exact: true }).fill('2');
      await page.waitForFunction((t) => document.body.dataset.synthStyles === t, tag);
    }
    const expected = viewerReport(named);
    await page.waitForFunction((summary) => document.getElementById('plausibility').textContent.includes(summary), expected.summary);
    assert.equal(await readout.getAttribute('data-grade'), expected.grade);
    const headline = await readout.locator('summary').textContent();
    assert.equal(headline, `Plausibility: ${expected.grade} (${{ green: 'plausible', amber: 'check', red: 'implausible' }[expected.grade]}) — ${expected.summary}`);
    // Every check in words, with its grade.
    await readout.locator('summary').click();
    const items = await readout.locator('li').allTextContents();
    assert.deepEqual(items, expected.checks.map((c) => `${c.grade}: ${c.name} — ${c.reason}`));
    await screenshot(page, '#synthesis-panel', `plausibility-${tag ?? 'angry-0.50'}`);
    await readout.locator('summary').click();
  }

  // Save BVH: the file name carries the grade of the walk saved (4 cycles at 60 fps, the defaults).
  const saved = JSON.parse(synthesizer.report(valuesOf({ angry: 2 }), 4, 60));
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-bvh')]);
  assert.equal(download.suggestedFilename(), `synth_angry-2.00_4cycles_60fps_plausibility-${saved.grade}.bvh`);
  await page.waitForFunction((s) => document.getElementById('status').textContent.includes(`plausibility ${s}:`), saved.grade);
  assert.deepEqual(errors, []);
  await context.close();
});
