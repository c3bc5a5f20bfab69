// Point lights with Travel: the dots walk away from where they started and stay drawn (they
// were culled by the instanced mesh's first bounding sphere, leaving a black view).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, stopApp, openApp, screenshot } from '../support/browser.mjs';

let app;
before(async () => (app = await startApp({ motion: true })));
after(() => stopApp(app));

/** Fraction of pixels brighter than `level` in every channel (the white dots on black). */
function brightFraction(png, level = 160) {
  let bright = 0;
  for (let i = 0; i < png.data.length; i += 4)
    if (png.data[i] > level && png.data[i + 1] > level && png.data[i + 2] > level) bright++;
  return bright / (png.width * png.height);
}

test('point lights keep being drawn while the walker travels', async () => {
  const { page, errors } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 });
  await page.check('input[name=display][value=points]');
  await page.waitForTimeout(500);
  const inPlace = brightFraction(await screenshot(page, '#viewport', 'point-lights-in-place'));
  assert.ok(inPlace > 0.0005, `no dots in place: ${inPlace}`);
  await page.check('input[name=travel][value=travel]');
  // Several seconds of walking: metres away from the first frame's bounding sphere.
  for (const seconds of [2, 4, 6]) {
    await page.waitForTimeout(2000);
    const shot = await screenshot(page, '#viewport', `point-lights-travel-${seconds}s`);
    const travelling = brightFraction(shot);
    assert.ok(travelling > 0.5 * inPlace, `after ${seconds} s of travel the dots are gone: ${travelling} vs ${inPlace} in place`);
  }
  assert.deepEqual(errors, []);
  await page.close();
});
