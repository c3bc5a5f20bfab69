// The vertical slice in a real browser: drop a BVH, the wasm worker parses it, three.js draws it.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot, changedFraction } from '../support/browser.mjs';
import { walkingFigureBvh, brokenBvh } from '../support/make-bvh.mjs';

let server;
let browser;
before(async () => ({ server, browser } = await startApp({ motion: true })));
after(() => stopApp({ server, browser }));

test('a dropped BVH is drawn and plays; a broken one shows its error and the animation keeps playing', async () => {
  const { page, errors } = await openApp(browser, server.url);
  await clearApp(page);
  await page.waitForTimeout(200);
  const empty = await screenshot(page, '#viewport', 'foundation-1-empty');

  await dropFiles(page, 'body', [{ name: 'walker.bvh', text: walkingFigureBvh({ frames: 60, fps: 30 }) }]);
  await page.waitForFunction(() => document.body.dataset.loaded === 'walker.bvh');
  await page.waitForTimeout(300);
  const drawn = await screenshot(page, '#viewport', 'foundation-2-walker');
  const drawnFraction = changedFraction(empty, drawn);
  assert.ok(drawnFraction > 0.002, `the skeleton changed only ${(drawnFraction * 100).toFixed(3)}% of the canvas`);
  assert.match(await page.textContent('#motion-info'), /walker\.bvh: 9 joints, 60 frames, 30\.00 fps/);
  // No reduced-motion preference: the walker plays at once and no note says otherwise.
  assert.equal(await page.textContent('#play'), 'Pause');
  assert.equal(await page.isVisible('#paused-note'), false);

  const { text, line, column } = brokenBvh();
  await dropFiles(page, 'body', [{ name: 'broken.bvh', text }]);
  const error = page.locator('#errors li');
  await error.first().waitFor();
  const message = await error.first().textContent();
  assert.ok(message.startsWith(`broken.bvh:${line}:${column}: error: `), message);
  assert.match(message, /'oops' is not a number/);
  assert.equal(await page.evaluate(() => document.body.dataset.loaded), 'walker.bvh');

  // Still playing: the frame counter moves and the picture changes. Both are sampled for up to
  // 4 s (the 60-frame clip loops every 2 s): a fresh-clone CI run once caught two identical
  // pictures 0.7 s apart while the counter moved (a stale capture of the WebGL canvas under load).
  const frameBefore = Number(await page.inputValue('#scrubber'));
  await page.waitForFunction((f) => Number(document.getElementById('scrubber').value) !== f, frameBefore, { polling: 50, timeout: 4000 });
  const before = await screenshot(page, '#viewport', 'foundation-3-after-error-a');
  let changed = 0;
  for (let attempt = 0; attempt < 8 && changed <= 0.0005; ++attempt) {
    await page.waitForTimeout(500);
    changed = changedFraction(before, await screenshot(page, '#viewport', 'foundation-4-after-error-b'));
  }
  assert.ok(changed > 0.0005, `the animation stopped after the broken file (${(changed * 100).toFixed(3)}% of the view changed in 4 s)`);

  // Pause holds the frame; the scrubber moves it.
  await page.click('#play');
  const paused = Number(await page.inputValue('#scrubber'));
  await page.waitForTimeout(300);
  assert.equal(Number(await page.inputValue('#scrubber')), paused);
  await page.locator('#scrubber').fill('10');
  await page.waitForTimeout(100);
  assert.equal(await page.textContent('#frame-label'), '11 / 60');
  assert.deepEqual(errors, []);
});
