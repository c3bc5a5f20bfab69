// A first-time visitor's way from opening the page to an angry-walk BVH, at 1280×720 and at
// 1920×1080, with only what a person sees: controls found by their role and visible label, each
// one on screen (not scrolled away) when it is needed. The page opens on the demo walks; the
// sliders' panel says they need an analysis and offers the button; then angry = 1 and Save BVH.
// The saved file must parse and walk. The interactions are counted and the time measured
// (reported, not asserted).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { startApp, stopApp, screenshot, changedFraction, precomputedContext } from '../support/browser.mjs';
import { loadWasm } from '../support/wasm.mjs';

let server;
let browser;
before(async () => ({ server, browser } = await startApp({ motion: true })));
after(() => stopApp({ server, browser }));

// Fraction of pixels within `tolerance` of an RGB colour.
function colourFraction(image, [r, g, b], tolerance = 12) {
  let hits = 0;
  for (let i = 0; i < image.data.length; i += 4) {
    if (Math.abs(image.data[i] - r) <= tolerance && Math.abs(image.data[i + 1] - g) <= tolerance && Math.abs(image.data[i + 2] - b) <= tolerance) hits++;
  }
  return hits / (image.width * image.height);
}

// Fraction of pixels brighter than the dark background, grid and floor lines (the mannequin).
function brightFraction(image) {
  let bright = 0;
  for (let i = 0; i < image.data.length; i += 4) if (Math.max(image.data[i], image.data[i + 1], image.data[i + 2]) > 150) bright++;
  return bright / (image.width * image.height);
}

const primaryButton = [0x1f, 0x5f, 0x86]; // button.primary in styles.css

// At 1280×720 the visitor analyses the demo walks live (as with their own files, or "Re-run live"); at
// 1920×1080 the page opens as a first visit does, with the demo's analysis precomputed when the page was
// built (one live demo analysis is enough: it is the costliest step of the browser tests).
for (const [width, height, shipped] of [[1280, 720, false], [1920, 1080, true]]) {
  const size = `${width}x${height}`;
  const path = shipped ? 'the precomputed analysis' : 'Analyse';
  test(`first use at ${width}×${height}: demo walks → ${path} → angry → Save BVH, and the BVH walks`, async (t) => {
    const options = { viewport: { width, height }, acceptDownloads: true };
    const context = shipped ? await precomputedContext(browser, options) : await browser.newContext(options);
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (error) => errors.push(error.message));
    page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
    let interactions = 0;
    // What a person can use without scrolling: visible, enabled, and wholly inside the window.
    const onScreen = async (locator, what) => {
      await locator.waitFor({ state: 'visible' });
      const box = await locator.boundingBox();
      assert.ok(box && box.x >= 0 && box.y >= 0 && box.x + box.width <= width && box.y + box.height <= height,
        `${what} is off-screen at ${size}: ${JSON.stringify(box)}`);
      assert.equal(await locator.isEnabled(), true, `${what} is disabled`);
    };
    const started = Date.now();
    await page.goto(server.url);

    // 1. Opened: the demo walks are listed and one plays; the sliders' panel explains itself and offers the next step.
    await page.getByText(/^195 files: 195 loaded/).waitFor({ timeout: 60_000 });
    const styles = page.getByRole('region', { name: 'Emotional style' });
    const angry = page.getByRole('slider', { name: 'angry', exact: true });
    if (shipped) {
      await page.getByText(/^Demo corpus \(195 walks\) with its precomputed analysis/).waitFor({ timeout: 60_000 });
      await onScreen(angry, 'the angry slider');
      await page.waitForTimeout(300);
      const stage = await screenshot(page, '#viewport', `first-use-${size}-1a-opened-stage`);
      assert.ok(brightFraction(stage) > 0.01, `no walker drawn on opening (${brightFraction(stage)})`);
      await screenshot(page, 'body', `first-use-${size}-3-analysed`);
    } else {
      await styles.getByText('The sliders appear once the walks are analysed').waitFor();
      const analyse = styles.getByRole('button', { name: 'Analyse the walks' });
      await onScreen(analyse, 'the "Analyse the walks" button');
      await page.waitForTimeout(300);
      const opened = await screenshot(page, 'body', `first-use-${size}-1-opened`);
      const stage = await screenshot(page, '#viewport', `first-use-${size}-1a-opened-stage`);
      assert.ok(brightFraction(stage) > 0.01, `no walker drawn on opening (${brightFraction(stage)})`);
      const button = await screenshot(page, '#styles-analyse', `first-use-${size}-1b-analyse-button`);
      assert.ok(colourFraction(button, primaryButton) > 0.5, 'the "Analyse the walks" button is not drawn as the primary action');
      assert.ok(colourFraction(opened, primaryButton) < 0.01, 'the primary colour is spread over the page');

      // 2. Analyse: the Analyse tab opens with its progress bar; the sliders appear when it is done.
      await analyse.click();
      interactions++;
      await page.getByRole('tab', { name: /Analyse/, selected: true }).waitFor();
      await page.getByRole('progressbar').waitFor({ timeout: 10_000 });
      await screenshot(page, 'body', `first-use-${size}-2-analysing`);
      await angry.waitFor({ timeout: 300_000 });
      await page.getByText(/^Done in [\d.]+ s\. Next: move the style sliders on the right/).waitFor();
      await onScreen(angry, 'the angry slider');
      await screenshot(page, 'body', `first-use-${size}-3-analysed`);
    }

    // 3. angry = 1: the value reads 1.00 next to its name and the walker changes (paused only to compare pixels).
    const pause = page.getByRole('button', { name: 'Pause' });
    await pause.click();
    const neutral = await screenshot(page, '#viewport', `first-use-${size}-4a-neutral-stage`);
    await angry.fill('1');
    interactions++;
    await styles.locator('output[for]', { hasText: '1.00' }).waitFor();
    await page.waitForFunction(() => document.body.dataset.synthStyles === 'angry-1.00');
    await page.waitForTimeout(150);
    const angryStage = await screenshot(page, '#viewport', `first-use-${size}-4b-angry-stage`);
    assert.ok(changedFraction(neutral, angryStage) > 0.002, 'the angry slider did not change the walker');
    await page.getByRole('button', { name: 'Play' }).click();
    await screenshot(page, 'body', `first-use-${size}-4-angry`);

    // 4. Save BVH, right under the sliders.
    const save = styles.getByRole('button', { name: 'Save BVH' });
    await onScreen(save, 'Save BVH');
    const [download] = await Promise.all([page.waitForEvent('download'), save.click()]);
    interactions++;
    const seconds = (Date.now() - started) / 1000;
    await screenshot(page, 'body', `first-use-${size}-5-saved`);
    t.diagnostic(`${size}: ${interactions} interactions (clicks and one slider move), ${seconds.toFixed(1)} s from opening the page to the download`);
    assert.match(download.suggestedFilename(), /^synth_angry-1\.00_4cycles_60fps_plausibility-(green|amber|red)\.bvh$/);

    // Looking around afterwards: the Emotions tab opens at its title even though the Analyse tab was
    // scrolled down to its plots, and the Analyse tab comes back where it was left.
    if (shipped) await page.getByRole('tab', { name: /Analyse/ }).click();
    await page.getByRole('tab', { name: /Analyse/ }).hover();
    await page.mouse.move(100, height / 2);
    await page.mouse.wheel(0, 400);
    await page.waitForFunction(() => document.querySelector('.sidebar').scrollTop > 0);
    const analyseScroll = await page.evaluate(() => document.querySelector('.sidebar').scrollTop);
    await page.getByRole('tab', { name: /Emotions/ }).click();
    await onScreen(page.getByRole('heading', { name: 'Emotion-specific features' }), 'the Emotions title');
    await onScreen(page.getByRole('slider', { name: /^Sparsity γ/ }), 'the sparsity slider');
    await screenshot(page, 'body', `first-use-${size}-6-emotions-tab`);
    await page.getByRole('tab', { name: /Analyse/ }).click();
    assert.equal(await page.evaluate(() => document.querySelector('.sidebar').scrollTop), analyseScroll);

    // The file parses without a diagnostic, and walks: four gait cycles found by the foot contacts, moving forward.
    const text = await readFile(await download.path(), 'utf8');
    const wasm = await loadWasm();
    const { motion, diagnostics } = wasm.parseBvh(text, download.suggestedFilename());
    assert.deepEqual(diagnostics, []);
    try {
      assert.ok(Math.abs(motion.frameTime - 1 / 60) < 1e-6, `frame time ${motion.frameTime}`);
      const gait = wasm.analyseGait(motion, {});
      assert.equal(gait.usable, true, gait.reason);
      assert.ok(gait.cycles.length >= 3, `${gait.cycles.length} gait cycles in a 4-cycle walk`);
      assert.ok(gait.speed > 0.3, `walking speed ${gait.speed}`);
    } finally {
      motion.delete();
    }
    assert.deepEqual(errors, []);
    await context.close();
  });
}
