// The app in headless Chromium (SwiftShader WebGL, tests/support/browser.mjs), built by
// `vite build` into dist/: on a fresh page (empty storage), the time from navigation start to
// the wasm core being ready, to the built-in demo corpus's first file being shown, and to the
// first animation frame drawn after it; then the time from dropping a demo BVH file to its first
// drawn frame (the add-or-replace question answered "add"); frames per second of the avatar, idle and while an input is moved; frames per
// second of the compare view (three walkers: recorded, anechoic, PCA); the first-use times
// (click on "Analyse the walks" -> sliders -> Fig. 1 complete). Median of repeated page
// loads, one JSON line per measurement. The render scale the viewer settled on (it lowers the
// resolution while frames miss 1/60 s) is reported with each frame rate.
//
// Style sliders (#style-sliders, after an analysis of the demo corpus) are moved at 30 Hz; each
// move re-synthesises a cycle in the worker.
//   node bench/browser.mjs [repeats]
import { existsSync, readFileSync, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser, dropFiles } from '../tests/support/browser.mjs';
import { chromiumCpuMs } from '../tests/support/chromium-cpu.mjs';
import { loadWasm } from '../tests/support/wasm.mjs';

const root = fileURLToPath(new URL('../', import.meta.url));
const chromium = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
if (!existsSync(`${root}dist/index.html`) || !existsSync(chromium)) {
  process.stderr.write(`browser.mjs: skip, ${existsSync(chromium) ? 'dist/ missing (vite build)' : `no Chromium at ${chromium}`}\n`);
  process.exit(0);
}
const repeats = Math.max(1, Number(process.argv[2] ?? 2));
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];

/** CPU ms per frame by process type between two chromiumCpuMs() readings. */
function cpuPerFrame(before, after, frames) {
  return Object.fromEntries(['gpu-process', 'renderer'].filter((k) => k in after)
    .map((k) => [k, (after[k] - (before[k] ?? 0)) / Math.max(1, frames)]));
}

// Recorded in the page from the first script on: when body data attributes change, and frames.
function instrument() {
  window.__bench = { marks: {}, frames: 0 };
  const mark = () => {
    const d = document.body?.dataset;
    if (!d) return;
    if (d.wasm === 'ready' && !window.__bench.marks.wasmReady) window.__bench.marks.wasmReady = performance.now();
    if (d.sweep === 'done' && !window.__bench.marks.sweepDone) window.__bench.marks.sweepDone = performance.now();
    if (d.loaded && !window.__bench.marks.loaded) {
      window.__bench.marks.loaded = performance.now();
      requestAnimationFrame(() => requestAnimationFrame(() => { window.__bench.marks.firstFrame = performance.now(); }));
    }
  };
  new MutationObserver(mark).observe(document, { attributes: true, subtree: true, attributeFilter: ['data-wasm', 'data-loaded', 'data-sweep'] });
  const count = () => { window.__bench.frames++; requestAnimationFrame(count); };
  requestAnimationFrame(count);
}

// dist/ served as static files on a free loopback port (a second `vite preview` of the same
// project is refused while another one runs, e.g. during the end-to-end tests).
const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm',
  '.json': 'application/json', '.svg': 'image/svg+xml', '.png': 'image/png', '.ico': 'image/x-icon', '.bvh': 'text/plain' };
async function startServer() {
  const dist = join(root, 'dist');
  const server = createServer((request, response) => {
    const path = normalize(decodeURIComponent(new URL(request.url, 'http://x').pathname)).replace(/^([/\\])+/, '');
    let file = join(dist, path || 'index.html');
    if (!file.startsWith(dist) || !existsSync(file)) file = join(dist, 'index.html');
    else if (statSync(file).isDirectory()) file = join(file, 'index.html');
    response.writeHead(200, { 'Content-Type': types[extname(file)] ?? 'application/octet-stream' });
    response.end(readFileSync(file));
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  return { url: `http://127.0.0.1:${server.address().port}/`, stop: () => server.close() };
}

const wasm = await loadWasm();
const demoFile = wasm.generateDemoFile({ actors: 1, takes: 1 }, 2); // a01_angry_1.bvh
const server = await startServer();
const browser = await launchBrowser({ motion: true });
const startup = { wasmReady: [], loaded: [], firstFrame: [] };
const drop = [];
const firstUse = { clickToSliders: [], slidersToFig1: [] };
const phases = { idle: [], moving: [], compare: [] };
let note = '';
let sweepRunning = false;
try {
  for (let r = 0; r < repeats; ++r) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    await context.addInitScript(instrument);
    const page = await context.newPage();
    await page.goto(server.url);
    await page.waitForFunction(() => window.__bench.marks.firstFrame, null, { timeout: 60_000 });
    const marks = await page.evaluate(() => window.__bench.marks);
    for (const key of Object.keys(startup)) startup[key].push(marks[key]);
    // The rest of the corpus, then an analysis as a first-time visitor starts it (the sliders
    // panel's "Analyse the walks"): the time until the style sliders exist, and until the
    // background Fig. 1 sweep that follows has finished.
    await page.waitForFunction(() => document.body.dataset.session, null, { timeout: 120_000 });
    const clicked = await page.evaluate(() => performance.now());
    await page.click('#styles-analyse');
    await page.waitForFunction(() => document.querySelectorAll('#style-sliders input').length > 0, null, { timeout: 600_000, polling: 50 });
    const slidersReady = await page.evaluate(() => performance.now());
    firstUse.clickToSliders.push(slidersReady - clicked);
    const sweepFinished = await page.waitForFunction(() => window.__bench.marks.sweepDone, null, { timeout: 900_000 })
      .then(() => true, () => false);
    if (sweepFinished) firstUse.slidersToFig1.push((await page.evaluate(() => window.__bench.marks.sweepDone)) - slidersReady);

    // A dropped demo file: from the drop to its first drawn frame.
    const t0 = await page.evaluate(() => {
      window.__bench.marks.loaded = undefined;
      window.__bench.marks.firstFrame = undefined;
      delete document.body.dataset.loaded;
      return performance.now();
    });
    await dropFiles(page, 'body', [{ name: `dropped_${demoFile.name}`, text: demoFile.text }]);
    // Files dropped over the demo walks: the page asks whether to add them or replace the demo.
    await page.click('#add-dialog button[value=add]');
    await page.waitForFunction((name) => document.body.dataset.loaded === name && window.__bench.marks.firstFrame,
      `dropped_${demoFile.name}`, { timeout: 60_000 });
    drop.push((await page.evaluate(() => window.__bench.marks.firstFrame)) - t0);

    // Frames per second over 3 s, idle and while an input moves at 30 Hz; then the compare view.
    // Measured after the explained-variance sweep ended (waited for above): it computes in a
    // second worker and would take the frames' CPU.
    if (!sweepFinished) sweepRunning = true;
    await page.evaluate(() => {
      const emotion = [...document.querySelectorAll('#style-sliders input[type="range"]')].filter((i) => !i.disabled);
      const inputs = emotion.length ? emotion : [document.getElementById('speed')];
      window.__bench.note = emotion.length ? `${emotion.length} emotion sliders moved` : 'no emotion sliders on the page yet: the playback-speed slider was moved';
      window.__bench.count = async (move) => {
        const start = window.__bench.frames;
        const t = performance.now();
        let k = 0;
        const timer = move ? setInterval(() => {
          for (const input of inputs) {
            const lo = Number(input.min), hi = Number(input.max);
            input.value = String(lo + ((Math.sin(k / 5) + 1) / 2) * (hi - lo));
            input.dispatchEvent(new Event('input', { bubbles: true }));
          }
          k++;
        }, 33) : null;
        await new Promise((resolve) => setTimeout(resolve, 3000));
        if (timer) clearInterval(timer);
        const frames = window.__bench.frames - start;
        const badge = document.querySelector('.render-scale')?.dataset ?? {};
        return { frames, fps: (frames * 1000) / (performance.now() - t), scale: Number(badge.scale ?? 1), antialias: badge.antialias ?? '',
          walkers: Math.max(1, document.querySelectorAll('.actor-label').length) };
      };
    });
    const count = async (phase, move) => {
      const before = chromiumCpuMs();
      const r = await page.evaluate((m) => window.__bench.count(m), move);
      phases[phase].push({ ...r, cpu: cpuPerFrame(before, chromiumCpuMs(), r.frames) });
      return r;
    };
    await count('idle', false);
    await count('moving', true);
    note = await page.evaluate(() => window.__bench.note);

    // The compare view of the first trial: three walkers side by side, 1 s to settle.
    await page.click('#tab-compare');
    await page.waitForFunction(() => document.querySelectorAll('#compare-trial option').length > 0, null, { timeout: 60_000 });
    await page.click('#compare-show');
    await page.waitForFunction(() => document.body.dataset.loaded === 'compare', null, { timeout: 60_000 });
    await page.waitForTimeout(1000);
    const compared = await count('compare', false);
    if (compared.walkers !== 3) throw new Error(`compare view shows ${compared.walkers} walkers, expected 3`);
    await context.close();
  }
} finally {
  await browser.close();
  server.stop();
}
const ms = (v) => +median(v).toFixed(0);
console.log(JSON.stringify({ bench: 'browser', measure: 'startup', repeats, wasm_ready_ms: ms(startup.wasmReady),
  demo_file_shown_ms: ms(startup.loaded), first_frame_ms: ms(startup.firstFrame),
  note: 'navigation start -> wasm ready -> demo corpus generated and its first file shown -> next animation frame' }));
console.log(JSON.stringify({ bench: 'browser', measure: 'first use', repeats, viewport: '1280x720', open_to_first_frame_ms: ms(startup.firstFrame),
  click_to_sliders_ms: ms(firstUse.clickToSliders),
  sliders_to_fig1_ms: firstUse.slidersToFig1.length ? ms(firstUse.slidersToFig1) : null,
  load_average: existsSync('/proc/loadavg') ? +readFileSync('/proc/loadavg', 'utf8').split(' ')[0] : null,
  note: 'demo corpus (195 walks): "Analyse the walks" clicked -> style sliders on the page -> background Fig. 1 sweep done' +
    (firstUse.slidersToFig1.length < firstUse.clickToSliders.length ? `; the sweep did not finish within 15 min in ${firstUse.clickToSliders.length - firstUse.slidersToFig1.length} load(s)` : '') }));
console.log(JSON.stringify({ bench: 'browser', measure: 'drop', repeats, file: demoFile.name, bytes: demoFile.text.length,
  drop_to_first_frame_ms: ms(drop) }));
const of = (phase, pick) => median(phases[phase].map(pick));
const cpu = (phase, type) => +of(phase, (r) => r.cpu[type] ?? NaN).toFixed(1);
console.log(JSON.stringify({ bench: 'browser', measure: 'fps', repeats, viewport: '1280x720', renderer: 'SwiftShader (software WebGL)',
  fps_idle: +of('idle', (r) => r.fps).toFixed(1), fps_moving_input: +of('moving', (r) => r.fps).toFixed(1),
  fps_compare_3_walkers: +of('compare', (r) => r.fps).toFixed(1),
  render_scale_idle: of('idle', (r) => r.scale), render_scale_moving: of('moving', (r) => r.scale), render_scale_compare: of('compare', (r) => r.scale),
  antialias: phases.idle[0].antialias,
  gpu_ms_per_frame_idle: cpu('idle', 'gpu-process'), page_ms_per_frame_idle: cpu('idle', 'renderer'),
  gpu_ms_per_frame_moving: cpu('moving', 'gpu-process'), page_ms_per_frame_moving: cpu('moving', 'renderer'),
  gpu_ms_per_frame_compare: cpu('compare', 'gpu-process'), page_ms_per_frame_compare: cpu('compare', 'renderer'),
  load_average: existsSync('/proc/loadavg') ? +readFileSync('/proc/loadavg', 'utf8').split(' ')[0] : null,
  note: `${note}${sweepRunning ? '; the background sweep was still running' : ''}; *_ms_per_frame: CPU time of the GPU process (SwiftShader) and of the page's renderer process per drawn frame` }));
