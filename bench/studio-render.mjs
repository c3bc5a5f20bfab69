// The stimulus studio in headless Chromium (SwiftShader, tests/support/browser.mjs, the built
// dist/): a 3 s, 60 fps, 1280x720 point-light stimulus rendered frame by frame and saved as WebM
// (VP9) and, where this Chromium encodes H.264, MP4, with the ratio of its duration to the render
// time (> 1 = faster than real time), and the same as a mannequin (WebM); and the 12-stimulus set of the reproducibility tests
// (tests/support/stimuli.mjs, 1280x720, 30 frames each) typed into the design table and saved as
// one zip with a WebM per stimulus, its total time. Times are the page's own (from the click to
// the file), one run each. Prints JSON lines.
//   node bench/studio-render.mjs
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { startApp, stopApp, openApp } from '../tests/support/browser.mjs';
import { loadWasm, smallDemoModelJson } from '../tests/support/wasm.mjs';
import { twelveStimuliDesign } from '../tests/support/stimuli.mjs';

const root = fileURLToPath(new URL('../', import.meta.url));
if (!existsSync(`${root}dist/index.html`) || !existsSync(process.env.CHROMIUM_PATH ?? '/usr/bin/chromium')) {
  process.stderr.write('studio-render.mjs: skip, dist/ or Chromium missing\n');
  process.exit(0);
}

const app = await startApp();
try {
  const modelText = smallDemoModelJson(await loadWasm());
  const { page } = await openApp(app.browser, app.server.url, { width: 1280, height: 720 });
  await page.setInputFiles('#model-input', { name: 'model.json', mimeType: 'application/json', buffer: Buffer.from(modelText) });
  await page.waitForFunction(() => document.getElementById('status').textContent === 'Loaded the model model.json');
  await page.click('#tab-stimuli');
  await page.waitForFunction(() => document.getElementById('stimuli-panel').dataset.studio === 'ready', null, { timeout: 60_000 });
  const fill = async (values) => {
    for (const [name, value] of Object.entries(values)) await page.fill(`#stim-${name}`, String(value));
    await page.dispatchEvent('#stim-fps', 'change');
  };
  await fill({ width: 1280, height: 720, duration: 3, fps: 60 });
  await page.selectOption('#stim-durationUnit', 's');
  await page.waitForFunction(() => document.getElementById('stim-support').dataset.webm);
  for (const format of ['webm', 'mp4']) {
    if (format === 'mp4' && (await page.getAttribute('#stim-support', 'data-mp4')) !== 'true') {
      console.log(JSON.stringify({ bench: 'studio_render_3s_60fps', format, note: 'this Chromium cannot encode H.264' }));
      continue;
    }
    await page.selectOption('#stim-format', format);
    await Promise.all([page.waitForEvent('download', { timeout: 300_000 }), page.click('#stim-render')]);
    const { frames, seconds } = JSON.parse(await page.getAttribute('#stimuli-panel', 'data-last-render'));
    console.log(JSON.stringify({ bench: 'studio_render_3s_60fps', format, display: 'dots', width: 1280, height: 720, frames,
      render_s: +seconds.toFixed(2), real_time_ratio: +(3 / seconds).toFixed(2) }));
  }

  // The same stimulus shown as a mannequin (WebGL through SwiftShader, then the same encoder).
  await page.selectOption('#stim-display', 'mannequin');
  await page.selectOption('#stim-format', 'webm');
  await Promise.all([page.waitForEvent('download', { timeout: 300_000 }), page.click('#stim-render')]);
  const body = JSON.parse(await page.getAttribute('#stimuli-panel', 'data-last-render'));
  console.log(JSON.stringify({ bench: 'studio_render_3s_60fps', format: 'webm', display: 'mannequin', width: 1280, height: 720,
    frames: body.frames, render_s: +body.seconds.toFixed(2), real_time_ratio: +(3 / body.seconds).toFixed(2) }));
  await page.selectOption('#stim-display', 'dots');

  // The 12-stimulus set: base parameters and factors as in the reproducibility design.
  const { base, factors } = twelveStimuliDesign;
  await page.uncheck('#stim-use-sliders');
  await fill({ duration: base.duration, fps: base.fps, seed: base.seed, walkerHeight: base.walkerHeight });
  for (const [i, f] of factors.entries()) {
    await page.click('#stim-add-factor');
    await page.fill(`[aria-label="factor ${i + 1} name"]`, f.name);
    await page.selectOption(`[aria-label="factor ${i + 1} parameter"]`, f.parameter ?? '');
    await page.fill(`[aria-label="factor ${i + 1} levels"]`, JSON.stringify(f.levels));
    await page.dispatchEvent(`[aria-label="factor ${i + 1} levels"]`, 'change');
  }
  await page.waitForFunction(() => document.getElementById('stim-set-count').dataset.count === '12');
  await page.selectOption('#stim-set-video', 'webm');
  await Promise.all([page.waitForEvent('download', { timeout: 600_000 }), page.click('#stim-make-set')]);
  const { count, seconds } = JSON.parse(await page.getAttribute('#stimuli-panel', 'data-last-set'));
  console.log(JSON.stringify({ bench: 'studio_set_12', stimuli: count, frames_each: 30, width: 1280, height: 720, video: 'webm',
    total_s: +seconds.toFixed(2), note: 'CSV + BVH + WebM of each stimulus, manifests, zip' }));
  await page.close();
} finally {
  await stopApp(app);
}
