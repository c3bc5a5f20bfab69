// Loading several files (one broken), display modes, exports, and a session that survives a reload.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { startApp, stopApp, openApp, clearApp, dropFiles, screenshot, changedFraction } from '../support/browser.mjs';
import { walkingFigureBvh, brokenBvh } from '../support/make-bvh.mjs';

let server;
let browser;
before(async () => ({ server, browser } = await startApp({ motion: true })));
after(() => stopApp({ server, browser }));

function meanBrightness(png) {
  let sum = 0;
  for (let i = 0; i < png.data.length; i += 4) sum += png.data[i] + png.data[i + 1] + png.data[i + 2];
  return sum / (png.width * png.height * 3);
}

test('files, point lights, exports and a session that survives a reload', async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 }, acceptDownloads: true });
  const { page, errors } = await openApp(context, server.url);
  await clearApp(page);
  const broken = brokenBvh();
  await dropFiles(page, 'body', [
    { name: 'slow.bvh', text: walkingFigureBvh({ frames: 90, fps: 30, strideDegrees: 20 }) },
    { name: 'broken.bvh', text: broken.text },
    { name: 'fast.bvh', text: walkingFigureBvh({ frames: 40, fps: 60, strideDegrees: 40 }) },
  ]);
  await page.waitForFunction(() => document.getElementById('file-summary').textContent.startsWith('3 files'));
  assert.equal(await page.textContent('#file-summary'), '3 files: 2 loaded (2 in use), 1 with errors');
  const diagnostic = await page.textContent('#file-table .diagnostic.error');
  assert.ok(diagnostic.startsWith(`broken.bvh:${broken.line}:${broken.column}: error:`), diagnostic);
  assert.equal(await page.evaluate(() => document.body.dataset.loaded), 'slow.bvh');

  // Another file plays when its name is clicked.
  await page.getByRole('button', { name: 'fast.bvh', exact: true }).click();
  await page.waitForFunction(() => document.body.dataset.loaded === 'fast.bvh');
  assert.match(await page.textContent('#motion-info'), /fast\.bvh: 9 joints, 40 frames, 60\.00 fps/);

  // Point lights: white dots on black.
  const shaded = await screenshot(page, '#viewport', 'basics-1-mannequin');
  await page.getByLabel('Point lights').check();
  await page.waitForTimeout(200);
  const dots = await screenshot(page, '#viewport', 'basics-2-point-lights');
  assert.ok(meanBrightness(dots) < meanBrightness(shaded) * 0.5, 'the point-light view is not dark');
  let bright = 0;
  for (let i = 0; i < dots.data.length; i += 4) if (dots.data[i] > 200 && dots.data[i + 1] > 200 && dots.data[i + 2] > 200) bright++;
  assert.ok(bright > 30, `only ${bright} white pixels: no dots drawn`);
  await page.getByLabel('Connecting lines').check();
  await page.click('button[data-view="front"]');
  await page.waitForTimeout(200);
  const front = await screenshot(page, '#viewport', 'basics-3-front-lines');
  assert.ok(changedFraction(dots, front) > 0.001, 'the front view with lines looks like the side view');

  // Marker CSV: a header and one row per frame and dot.
  const [csvDownload] = await Promise.all([page.waitForEvent('download'), page.click('#export-points')]);
  assert.match(csvDownload.suggestedFilename(), /^fast_point-lights_front-view_in-place\.csv$/);
  const csv = (await readFile(await csvDownload.path(), 'utf8')).trim().split('\n');
  assert.equal(csv[0], 'frame,time_s,joint,x,y,z,ndc_x,ndc_y,pixel_x,pixel_y');
  const dotsPerFrame = csv.filter((l) => l.startsWith('0,')).length;
  assert.ok(dotsPerFrame >= 9, `${dotsPerFrame} dots per frame`);
  assert.equal(csv.length - 1, 40 * dotsPerFrame);

  // Video: a real WebM file (EBML magic number).
  await page.fill('#video-seconds', '1');
  await page.selectOption('#video-size', '640x480');
  const [videoDownload] = await Promise.all([page.waitForEvent('download', { timeout: 20_000 }), page.click('#export-video')]);
  assert.match(videoDownload.suggestedFilename(), /^fast_points_front_640x480_1s\.webm$/);
  const video = await readFile(await videoDownload.path());
  assert.deepEqual([...video.subarray(0, 4)], [0x1a, 0x45, 0xdf, 0xa3]);
  assert.ok(video.length > 1000);

  // Reload: the same files come back, the shown one too.
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session === 'restored', null, { timeout: 30_000 });
  assert.equal(await page.textContent('#file-summary'), '3 files: 2 loaded (2 in use), 1 with errors');
  assert.equal(await page.evaluate(() => document.body.dataset.loaded), 'fast.bvh');

  // Clear session: gone now, and a reload starts afresh with the demo corpus.
  await clearApp(page);
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session === 'new', null, { timeout: 60_000 });
  assert.match(await page.textContent('#file-summary'), /^195 files: 195 loaded/);
  assert.deepEqual(errors, []);
  await context.close();
});
