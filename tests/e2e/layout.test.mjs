// Every screen: at 390x844 (phone), 800x600, 1280x720, 1920x1080 and 3840x2160 (4K; and 1920x1080
// at 2 device pixels per CSS pixel) the page has no horizontal overflow, no text under 14 px, and
// every control of the main workflow can be scrolled to and clicked (open files, analyse, the
// style sliders, exports, transport); on large screens the Files panel grows with the window (file
// names on at most two lines, every column of the table in view); the larger-text mode is
// remembered; on a touch screen one finger orbits the view and two fingers zoom it. Screenshots
// of each layout go to test-artifacts/layout-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { startApp, stopApp, openApp, artifactsDir, changedFraction, averagedCells } from '../support/browser.mjs';
import { loadWasm, smallDemoModelJson } from '../support/wasm.mjs';

let app;
let modelText;
before(async () => {
  app = await startApp();
  const wasm = await loadWasm();
  modelText = smallDemoModelJson(wasm);
});
after(() => stopApp(app));

async function loadModel(page) {
  await page.setInputFiles('#model-input', { name: 'model.json', mimeType: 'application/json', buffer: Buffer.from(modelText) });
  await page.waitForFunction(() => document.getElementById('status').textContent === 'Loaded the model model.json');
  await page.waitForFunction(() => document.body.dataset.loaded === 'synthesis');
}

async function fullPage(page, name) {
  mkdirSync(artifactsDir, { recursive: true });
  writeFileSync(join(artifactsDir, `${name}.png`), await page.screenshot({ fullPage: true }));
}

/** Page-wide horizontal overflow in CSS pixels (0 = none). */
const overflow = (page) => page.evaluate(() => Math.max(document.documentElement.scrollWidth, document.body.scrollWidth) - window.innerWidth);

/** Visible text (outside the SVG plots) set under `min` px: [{text, size}]. */
const smallText = (page, min = 14) => page.evaluate((limit) => {
  const out = [];
  for (const el of document.querySelectorAll('body *')) {
    if (el.closest('svg') || !el.getClientRects().length) continue;
    const own = [...el.childNodes].filter((n) => n.nodeType === Node.TEXT_NODE).map((n) => n.textContent.trim()).join(' ').trim();
    if (!own && !['INPUT', 'SELECT', 'BUTTON'].includes(el.tagName)) continue;
    const size = parseFloat(getComputedStyle(el).fontSize);
    if (size < limit) out.push({ text: (own || el.id || el.tagName).slice(0, 40), size });
  }
  return out;
}, min);

// The main workflow's controls, in the order a person uses them; tab-panel controls with their tab.
const workflow = [
  ['#open-files'], ['#open-folder'], ['#tab-files'], ['#file-table tbody tr:first-child td.name button'],
  ['#tab-analysis'], ['#run-analysis', '#tab-analysis'], ['#set-sources', '#tab-analysis'],
  ['#tab-emotions'], ['#tab-compare'],
  ['#style-sliders input[type=range]'], ['#styles-neutral'], ['#synth-cycles'], ['#export-bvh'], ['#export-synth-csv'],
  ['input[name=display][value=points]'], ['#dot-size'], ['button[data-view=front]'], ['input[name=travel][value=travel]'], ['#speed'],
  ['#export-video'], ['#export-model'], ['#load-model'], ['#share-link'], ['#export-points'],
  ['#play'], ['#scrubber'], ['#presenter-mode'],
];

/** The Files panel's table: the most lines a file name takes, and how far the table overflows its box sideways (px). */
const fileTableFit = (page) => page.evaluate(() => {
  const box = document.querySelector('#files-panel .table-scroll');
  const names = [...document.querySelectorAll('#file-table td.name button')];
  const lineHeight = parseFloat(getComputedStyle(names[0]).lineHeight) || 1.2 * parseFloat(getComputedStyle(names[0]).fontSize);
  const lines = Math.max(...names.map((b) => Math.round(b.getBoundingClientRect().height / lineHeight)));
  const fps = [...document.querySelectorAll('#file-table th')].find((th) => th.textContent === 'fps').getBoundingClientRect();
  return { lines, overflow: box.scrollWidth - box.clientWidth, fpsInView: fps.right <= box.getBoundingClientRect().right + 0.5 };
});

async function assertFilesPanelFits(page, size) {
  await page.click('#tab-files');
  const fit = await fileTableFit(page);
  assert.ok(fit.lines <= 2 && fit.overflow <= 0 && fit.fpsInView, `${size}: the Files panel is too narrow: ${JSON.stringify(fit)}`);
}

async function assertReachable(page, size) {
  for (const [selector, tab] of workflow) {
    if (tab) await page.click(tab);
    const control = page.locator(selector).first();
    await control.scrollIntoViewIfNeeded();
    // A trial click: visible, enabled, and the topmost element where a person would click.
    await control.click({ trial: true, timeout: 5000 }).catch((error) => {
      throw new Error(`${size}: ${selector} cannot be clicked: ${error.message.split("\n").slice(0, 12).join(" | ")}`);
    });
  }
}

/**
 * The 1920x1080 page, then the same page at 4K (3840x2160) and at 1920x1080 with 2 device pixels per
 * CSS pixel (a 4K screen at 200%): the three columns (whose controls the 1920x1080 test reaches),
 * the Files panel as wide as its table. The file's pages ask for reduced motion, so the walker is
 * paused: headless Chromium draws a 4K view in software, seconds a frame.
 */
async function largerScreens(page) {
  await assertFilesPanelFits(page, '1920x1080');
  const cdp = await page.context().newCDPSession(page);
  for (const [width, height, deviceScaleFactor] of [[3840, 2160, 1], [1920, 1080, 2]]) {
    const size = `${width}x${height}${deviceScaleFactor > 1 ? `@${deviceScaleFactor}x` : ''}`;
    await cdp.send('Emulation.setDeviceMetricsOverride', { width, height, deviceScaleFactor, mobile: false });
    assert.equal(await page.evaluate(() => [innerWidth, devicePixelRatio].join(' ')), `${width} ${deviceScaleFactor}`);
    assert.equal(await overflow(page), 0, `${size}: the page scrolls sideways`);
    assert.deepEqual(await smallText(page), [], `${size}: text under 14 px`);
    await assertFilesPanelFits(page, size);
    const view = await page.locator('#viewport').boundingBox();
    assert.ok(view.width >= 0.4 * width && view.height >= 0.6 * height, `${size}: the view is ${view.width}x${view.height}`);
    // The window as it is (Playwright's own screenshot would reset this emulation); the page does not scroll here.
    const { data } = await cdp.send('Page.captureScreenshot', { format: 'png' });
    writeFileSync(join(artifactsDir, `layout-${size}.png`), Buffer.from(data, 'base64'));
  }
  await cdp.send('Emulation.clearDeviceMetricsOverride');
}

for (const [width, height] of [[390, 844], [800, 600], [1280, 720], [1920, 1080]]) {
  const size = `${width}x${height}`;
  test(`layout at ${size}: no overflow, text >= 14 px, every workflow control reachable`, async () => {
    const { page, errors } = await openApp(app.browser, app.server.url, { width, height });
    await loadModel(page);
    await page.waitForTimeout(300);
    await fullPage(page, `layout-${size}`);
    assert.equal(await overflow(page), 0, `${size}: the page scrolls sideways`);
    assert.deepEqual(await smallText(page), [], `${size}: text under 14 px`);
    if (width === 1920) await largerScreens(page);
    await assertReachable(page, size);
    // A style slider moved with the pointer where it is drawn.
    const slider = page.locator('#style-sliders input[type=range]').first();
    await slider.scrollIntoViewIfNeeded();
    const before = await slider.inputValue();
    const box = await slider.boundingBox();
    await page.mouse.click(box.x + box.width * 0.9, box.y + box.height / 2);
    assert.notEqual(await slider.inputValue(), before, `${size}: the slider did not move`);
    await page.waitForFunction(() => /-1\.[5-9]|-2\.00/.test(document.body.dataset.synthStyles ?? '') || /\d/.test(document.body.dataset.synthStyles ?? ''));
    if (width === 390) {
      // The phone's view comes first, above the panels.
      const view = await page.locator('#viewport').boundingBox();
      const side = await page.locator('.sidebar').boundingBox();
      const controls = await page.locator('.controls').boundingBox();
      assert.ok(view.y + view.height <= controls.y && controls.y < side.y, `phone order: view ${view.y}, controls ${controls.y}, panels ${side.y}`);
      // The view stays pinned on screen while the page scrolls beneath it: at the slider just
      // moved, and at the bottom of the panels; what is scrolled to is below it, not under it.
      for (const selector of ['#style-sliders input[type=range]', '#tab-compare', '#export-points']) {
        const target = page.locator(selector).first();
        await target.scrollIntoViewIfNeeded();
        const [pinned, below, scrolled] = [await page.locator('#viewport').boundingBox(), await target.boundingBox(), await page.evaluate(() => scrollY)];
        assert.ok(pinned.y >= 0 && pinned.y + pinned.height <= height && pinned.height >= 0.3 * height, `${selector}: the view is at ${pinned.y}..${pinned.y + pinned.height}`);
        assert.ok(below.y >= pinned.y + pinned.height - 1, `${selector} at ${below.y} is under the view (to ${pinned.y + pinned.height}), scrolled ${scrolled}`);
      }
      writeFileSync(join(artifactsDir, 'layout-390x844-scrolled.png'), await page.screenshot()); // the window: the view over the panels
    }
    assert.deepEqual(errors, []);
    await page.close();
  });
}

test('larger-text mode: 21 px root, remembered across a reload, still no overflow at 1024x768', async () => {
  const { page, errors } = await openApp(app.browser, app.server.url, { width: 1024, height: 768 });
  const root = () => page.evaluate(() => parseFloat(getComputedStyle(document.documentElement).fontSize));
  assert.equal(await root(), 16);
  await fullPage(page, 'layout-1024x768');
  assert.equal(await overflow(page), 0);
  await page.click('#presenter-mode');
  assert.equal(await root(), 21);
  assert.equal(await page.getAttribute('#presenter-mode', 'aria-pressed'), 'true');
  await page.reload();
  await page.waitForFunction(() => document.body.dataset.session, null, { timeout: 60_000 });
  assert.equal(await root(), 21, 'the larger text was not remembered');
  assert.equal(await overflow(page), 0, 'presenter mode scrolls sideways');
  assert.deepEqual(await smallText(page, 18), [], 'presenter mode: text under 18 px');
  await loadModel(page);
  await page.waitForTimeout(300);
  await fullPage(page, 'layout-1024x768-presenter');
  await assertReachable(page, '1024x768 presenter');
  await page.click('#presenter-mode');
  assert.equal(await root(), 16);
  assert.deepEqual(errors, []);
  await page.close();
});

async function canvasPng(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const url = await page.$eval('#viewport', (c) => c.toDataURL('image/png'));
  return PNG.sync.read(Buffer.from(url.slice(url.indexOf(',') + 1), 'base64'));
}

function brightRows(png) {
  let rows = 0;
  for (let y = 0; y < png.height; ++y) {
    for (let x = 0; x < png.width; ++x) {
      const i = (y * png.width + x) * 4;
      if (Math.max(png.data[i], png.data[i + 1], png.data[i + 2]) > 120) {
        rows++;
        break;
      }
    }
  }
  return rows / png.height;
}

test('touch on a phone: one finger orbits the view, two fingers spread zoom in', async () => {
  const context = await app.browser.newContext({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });
  const { page, errors } = await openApp(context, app.server.url, { width: 390, height: 844 });
  // Paused (reduced motion): only the gestures change the picture.
  assert.equal(await page.getAttribute('#play', 'aria-pressed'), 'false');
  const cdp = await context.newCDPSession(page);
  const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
  const box = await page.locator('#viewport').boundingBox();
  const cx = box.x + box.width / 2;
  const cy = box.y + box.height / 2;
  const start = await canvasPng(page);
  await touch('touchStart', [[cx, cy]]);
  for (let k = 1; k <= 8; ++k) await touch('touchMove', [[cx + 12 * k, cy]]);
  await touch('touchEnd', []);
  const orbited = await canvasPng(page);
  const turned = changedFraction(averagedCells(start), averagedCells(orbited));
  assert.ok(turned > 0.01, `a one-finger drag changed ${(100 * turned).toFixed(2)}% of the view`);
  const before = brightRows(orbited);
  await touch('touchStart', [[cx - 20, cy], [cx + 20, cy]]);
  for (let k = 1; k <= 8; ++k) await touch('touchMove', [[cx - 20 - 12 * k, cy], [cx + 20 + 12 * k, cy]]);
  await touch('touchEnd', []);
  const after = brightRows(await canvasPng(page));
  assert.ok(after > before * 1.15, `two fingers spread: the walker is ${(100 * before).toFixed(1)}% then ${(100 * after).toFixed(1)}% of the view high`);
  assert.deepEqual(errors, []);
  await context.close();
});
