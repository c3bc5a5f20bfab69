// The app in headless Chromium (SwiftShader WebGL, tests/support/browser.mjs), built by
// `vite build` into dist/: on a fresh page (empty storage), the time from navigation start to
// the wasm core being ready, to the built-in demo corpus's first file being shown, and to the
// first animation frame drawn after it; then the time from dropping a demo BVH file to its first
// drawn frame; and frames per second of the avatar while an input is moved. Median of repeated
// page loads, one JSON line per measurement.
//
// Style sliders (#style-sliders, after an analysis of the demo corpus) are moved at 30 Hz; each
// move re-synthesises a cycle in the worker.
//   node bench/browser.mjs [repeats]
import { existsSync, readFileSync, statSync } from 'node:fs';
import { createServer } from 'node:http';
import { extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser, dropFiles } from '../tests/support/browser.mjs';
import { loadWasm } from '../tests/support/wasm.mjs';

const root = fileURLToPath(new URL('../', import.meta.url));
const chromium = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
if (!existsSync(`${root}dist/index.html`) || !existsSync(chromium)) {
  process.stderr.write(`browser.mjs: skip, ${existsSync(chromium) ? 'dist/ missing (vite build)' : `no Chromium at ${chromium}`}\n`);
  process.exit(0);
}
const repeats = Math.max(1, Number(process.argv[2] ?? 2));
const median = (v) => [...v].sort((a, b) => a - b)[Math.floor(v.length / 2)];

// Recorded in the page from the first script on: when body data attributes change, and frames.
function instrument() {
  window.__bench = { marks: {}, frames: 0 };
  const mark = () => {
    const d = document.body?.dataset;
    if (!d) return;
    if (d.wasm === 'ready' && !window.__bench.marks.wasmReady) window.__bench.marks.wasmReady = performance.now();
    if (d.loaded && !window.__bench.marks.loaded) {
      window.__bench.marks.loaded = performance.now();
      requestAnimationFrame(() => requestAnimationFrame(() => { window.__bench.marks.firstFrame = performance.now(); }));
    }
  };
  new MutationObserver(mark).observe(document, { attributes: true, subtree: true, attributeFilter: ['data-wasm', 'data-loaded'] });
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
const browser = await launchBrowser();
const startup = { wasmReady: [], loaded: [], firstFrame: [] };
const drop = [];
const fps = [];
const idleFps = [];
let note = '';
try {
  for (let r = 0; r < repeats; ++r) {
    const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
    await context.addInitScript(instrument);
    const page = await context.newPage();
    await page.goto(server.url);
    await page.waitForFunction(() => window.__bench.marks.firstFrame, null, { timeout: 60_000 });
    const marks = await page.evaluate(() => window.__bench.marks);
    for (const key of Object.keys(startup)) startup[key].push(marks[key]);
    // The rest of the corpus, then an analysis, so that the style sliders exist.
    await page.waitForFunction(() => document.body.dataset.session, null, { timeout: 120_000 });
    await page.click('#tab-analysis');
    await page.click('#run-analysis');
    await page.waitForFunction(() => document.querySelectorAll('#style-sliders input').length > 0, null, { timeout: 300_000 });

    // A dropped demo file: from the drop to its first drawn frame.
    const t0 = await page.evaluate(() => {
      window.__bench.marks.loaded = undefined;
      window.__bench.marks.firstFrame = undefined;
      delete document.body.dataset.loaded;
      return performance.now();
    });
    await dropFiles(page, 'body', [{ name: `dropped_${demoFile.name}`, text: demoFile.text }]);
    await page.waitForFunction((name) => document.body.dataset.loaded === name && window.__bench.marks.firstFrame,
      `dropped_${demoFile.name}`, { timeout: 60_000 });
    drop.push((await page.evaluate(() => window.__bench.marks.firstFrame)) - t0);

    // Frames per second over 3 s, idle and while an input moves at 30 Hz.
    const measured = await page.evaluate(async () => {
      const emotion = [...document.querySelectorAll('#style-sliders input[type="range"]')].filter((i) => !i.disabled);
      const inputs = emotion.length ? emotion : [document.getElementById('speed')];
      const count = async (move) => {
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
        return ((window.__bench.frames - start) * 1000) / (performance.now() - t);
      };
      return { idle: await count(false), moving: await count(true),
        note: emotion.length ? `${emotion.length} emotion sliders moved` : 'no emotion sliders on the page yet: the playback-speed slider was moved' };
    });
    idleFps.push(measured.idle);
    fps.push(measured.moving);
    note = measured.note;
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
console.log(JSON.stringify({ bench: 'browser', measure: 'drop', repeats, file: demoFile.name, bytes: demoFile.text.length,
  drop_to_first_frame_ms: ms(drop) }));
console.log(JSON.stringify({ bench: 'browser', measure: 'fps', repeats, viewport: '1280x720', renderer: 'SwiftShader (software WebGL)',
  fps_idle: +median(idleFps).toFixed(1), fps_moving_input: +median(fps).toFixed(1), note }));
