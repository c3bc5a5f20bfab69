// The viewer keeps its frame rate on slow machines: the adaptive render scale (decisions on the
// median frame interval, steps down to a floor and back up), then the real app with the
// animation-frame clock replaced, so that every frame seems to take 40 ms (or 10 ms) whatever the
// machine: the drawing buffer shrinks to the floor and the corner says so, the mannequin is still
// drawn over the same area; the point-light display stays at full resolution; fast frames keep
// full resolution; the frame readout is not repainted on every frame. No wall-clock frame rate is asserted (bench/browser.mjs measures it).
import { test, describe, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { RenderScale, renderScales } from '../../web/viewer/render-scale.js';
import { startApp, stopApp, openApp, screenshot } from '../support/browser.mjs';

const floor = renderScales[renderScales.length - 1];

/** Feeds `count` frames of `ms` each; returns the scale after every frame. */
function feed(scale, ms, count) {
  return Array.from({ length: count }, (_, i) => (scale.sample(typeof ms === 'function' ? ms(i) : ms), scale.scale));
}

test('render scale: slow frames step it down one window at a time, to the floor and no further', () => {
  const scale = new RenderScale({ windowFrames: 10 });
  const seen = feed(scale, 40, 10 * (renderScales.length + 3));
  assert.deepEqual([...new Set(seen)], renderScales);
  // Each step needs a whole window of slow frames.
  assert.equal(seen[8], 1);
  assert.equal(seen[9], renderScales[1]);
  assert.equal(scale.scale, floor);
});

test('render scale: frames on time, with jitter and the odd long frame, keep full resolution', () => {
  const scale = new RenderScale({ windowFrames: 10 });
  // 60 Hz display: 16.7 ms +- 2 ms, every seventh frame a 60 ms hitch (a garbage collection).
  const seen = feed(scale, (i) => (i % 7 === 6 ? 60 : 1000 / 60 + ((i * 37) % 9) / 2 - 2), 500);
  assert.ok(seen.every((s) => s === 1));
});

test('render scale: back up after frames are on time again; a step that cannot hold is retried later', () => {
  const scale = new RenderScale({ windowFrames: 10, upAfter: 2 });
  feed(scale, 40, 30);
  assert.equal(scale.scale, renderScales[3]);
  // Two windows on time: one step up.
  feed(scale, 16, 19);
  assert.equal(scale.scale, renderScales[3]);
  feed(scale, 16, 1);
  assert.equal(scale.scale, renderScales[2]);
  // That scale is too slow: down again, and the next try waits twice as long.
  feed(scale, 30, 10);
  assert.equal(scale.scale, renderScales[3]);
  feed(scale, 16, 39);
  assert.equal(scale.scale, renderScales[3]);
  feed(scale, 16, 1);
  assert.equal(scale.scale, renderScales[2]);
});

test('render scale: a long gap (hidden tab) is not a slow frame and discards the window', () => {
  const scale = new RenderScale({ windowFrames: 10 });
  feed(scale, 40, 9);
  scale.sample(5000);
  feed(scale, 40, 9);
  assert.equal(scale.scale, 1);
  scale.sample(40);
  assert.equal(scale.scale, renderScales[1]);
});

let server;
let browser;

// Animation frames whose timestamps advance by `step` ms per drawn frame; counts the frames.
function frameClock(step) {
  const request = window.requestAnimationFrame.bind(window);
  let lastReal = null;
  let fake = 0;
  window.__frames = 0;
  window.requestAnimationFrame = (callback) => request((now) => {
    if (now !== lastReal) {
      lastReal = now;
      fake += step;
      window.__frames++;
    }
    callback(fake);
  });
}

// Fraction of the pixels brighter than the background and the grid lines: the mannequin.
function figureFraction(image) {
  let bright = 0;
  for (let i = 0; i < image.data.length; i += 4) if (Math.max(image.data[i], image.data[i + 1], image.data[i + 2]) > 120) bright++;
  return bright / (image.width * image.height);
}

async function openWithFrameTime(step) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  await context.addInitScript(frameClock, step);
  const { page, errors } = await openApp(context, server.url);
  await page.waitForFunction(() => document.body.dataset.loaded, null, { timeout: 60_000 });
  return { context, page, errors };
}

const canvasState = (page) => page.evaluate(() => {
  const canvas = document.getElementById('viewport');
  const badge = document.querySelector('.render-scale');
  return { width: canvas.width, cssWidth: canvas.clientWidth, height: canvas.height, cssHeight: canvas.clientHeight,
    scale: Number(badge.dataset.scale), text: badge.textContent, antialias: badge.dataset.antialias };
});

// Pause at the first frame, so that two views show the same pose; shot a few frames later.
async function firstFrame(page, name) {
  const frames = await page.evaluate(() => {
    const scrubber = document.getElementById('scrubber');
    scrubber.value = '0';
    scrubber.dispatchEvent(new Event('input', { bubbles: true }));
    return window.__frames;
  });
  await page.waitForFunction((n) => window.__frames > n + 3 && document.getElementById('frame-label').textContent.startsWith('1 / '), frames);
  return screenshot(page, '#viewport', name);
}

describe('in the app', () => {
  before(async () => ({ server, browser } = await startApp({ motion: true })));
  after(() => stopApp({ server, browser }));

  test('slow frames (40 ms each) lower the pixel ratio to the floor; the mannequin is drawn as at full scale', async () => {
    const fast = await openWithFrameTime(10);
    const slow = await openWithFrameTime(40);
    try {
      await slow.page.waitForFunction((f) => Number(document.querySelector('.render-scale').dataset.scale) === f, floor, { timeout: 60_000 });
      const small = await canvasState(slow.page);
      assert.equal(small.width, Math.floor(small.cssWidth * floor));
      assert.equal(small.height, Math.floor(small.cssHeight * floor));
      assert.equal(small.text, `Render scale ${Math.round(floor * 100)}%`);
      // SwiftShader rasterises on the CPU: multisampling is left off there for the mannequin.
      assert.equal(small.antialias, 'off');

      // The point-light display is the stimulus: full resolution whatever the frame times, and on
      // a software rasteriser twice the pixels each way (averaged by the page, as multisampling would).
      await slow.page.check('input[name=display][value=points]');
      await slow.page.waitForFunction(() => document.querySelector('.render-scale').dataset.scale === '1');
      const frames = await slow.page.evaluate(() => window.__frames);
      await slow.page.waitForFunction((n) => window.__frames > n + 5 * 30, frames, { timeout: 60_000 });
      const dots = await canvasState(slow.page);
      assert.deepEqual([dots.scale, dots.antialias, dots.width, dots.height], [1, 'supersampled', 2 * dots.cssWidth, 2 * dots.cssHeight]);
      await slow.page.check('input[name=display][value=mannequin]');
      await slow.page.waitForFunction((f) => Number(document.querySelector('.render-scale').dataset.scale) === f, floor, { timeout: 60_000 });

      // As many frames at 10 ms: full resolution throughout.
      await fast.page.waitForFunction((n) => window.__frames > n, 5 * 30, { timeout: 60_000 });
      const full = await canvasState(fast.page);
      assert.equal(full.scale, 1);
      assert.equal(full.width, full.cssWidth);
      assert.equal(full.text, 'Render scale 100%');

      const sharp = figureFraction(await firstFrame(fast.page, 'viewer-performance-1-full-scale'));
      const soft = figureFraction(await firstFrame(slow.page, 'viewer-performance-2-floor-scale'));
      assert.ok(sharp > 0.004, `no mannequin at full scale (${sharp})`);
      assert.ok(soft > 0.7 * sharp && soft < 1.4 * sharp, `figure area ${sharp} at full scale, ${soft} at the floor`);
      assert.deepEqual(fast.errors, []);
      assert.deepEqual(slow.errors, []);
    } finally {
      await fast.context.close();
      await slow.context.close();
    }
  });

  test('the frame readout is updated at most 15 times a second of playback, not on every frame', async () => {
    const { context, page, errors } = await openWithFrameTime(10);
    try {
      // 120 drawn frames at 10 ms: 1.2 s of playback, so at most 18 readouts (one every 7th frame).
      const counted = await page.evaluate(async () => {
        const label = document.getElementById('frame-label');
        let changes = 0;
        const observer = new MutationObserver((records) => { changes += records.length; });
        observer.observe(label, { childList: true, characterData: true, subtree: true });
        const end = window.__frames + 120;
        await new Promise((resolve) => { const wait = () => (window.__frames >= end ? resolve() : setTimeout(wait, 20)); wait(); });
        observer.disconnect();
        return changes;
      });
      assert.ok(counted >= 10 && counted <= 18, `${counted} readouts in 120 frames`);
      assert.deepEqual(errors, []);
    } finally {
      await context.close();
    }
  });
});
