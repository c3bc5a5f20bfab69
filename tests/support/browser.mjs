// The built app (dist/) served by `vite preview` on a free loopback port, and Debian's
// Chromium in headless mode with WebGL through SwiftShader, driven by playwright-core.
import { spawn } from 'node:child_process';
import { createServer } from 'node:net';
import { appendFileSync, mkdirSync, writeFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { chromiumProcesses } from './chromium-cpu.mjs';

const root = fileURLToPath(new URL('../../', import.meta.url));
export const artifactsDir = join(root, 'test-artifacts');

function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.on('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
  });
}

export async function startServer() {
  if (!existsSync(join(root, 'dist/index.html'))) throw new Error('dist/ is missing: run `vite build` first');
  // Test files run two at a time: another file's server may take the free port first; then try another.
  for (let attempt = 1; ; attempt++) {
    try {
      return await startServerOnPort(await freePort());
    } catch (error) {
      if (attempt === 3 || !/already in use|EADDRINUSE/i.test(error.message)) throw error;
    }
  }
}

async function startServerOnPort(port) {
  // --bypass-lock: Vite 8 refuses a second `vite preview` of the same project while one runs, and test files run two at a time.
  const child = spawn(join(root, 'node_modules/.bin/vite'), ['preview', '--host', '127.0.0.1', '--port', String(port), '--strictPort', '--bypass-lock'], {
    cwd: root,
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let output = '';
  child.stdout.on('data', (d) => (output += d));
  child.stderr.on('data', (d) => (output += d));
  const url = `http://127.0.0.1:${port}/`;
  const deadline = Date.now() + 30_000;
  for (;;) {
    if (child.exitCode !== null) throw new Error(`vite preview exited:\n${output}`);
    try {
      if ((await fetch(url)).ok) break;
    } catch { /* not up yet */ }
    if (Date.now() > deadline) {
      child.kill();
      throw new Error(`vite preview did not answer on ${url} within 30 s:\n${output}`);
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  return { url, stop: () => child.kill() };
}

// The guided tour starts by itself on a first visit, over the page. Every page the tests open
// counts as a returning visitor (the tour was dismissed), except in firstVisitContext().
// A new session also shows the demo's precomputed analysis (web/analysis-origin.js); test pages open
// without it (no results, as before it was shipped), except in precomputedContext().
const storing = (entries) => {
  try {
    for (const [key, value] of entries) localStorage.setItem(key, value);
  } catch {
    // about:blank and other pages without storage
  }
};
const tourDismissed = ['anechoic-lab.tour', 'dismissed'];
const precomputedOff = ['anechoic-lab.precomputed', 'off'];

// Pages ask for reduced motion unless a file needs the walker playing (startApp({ motion: true })) or
// a test's page does (openApp(..., { motion: true }), newContext({ reducedMotion: 'no-preference' })):
// the app then opens with the walker paused, and a playing walker is most of what an e2e page
// costs in software WebGL (measured 0.56-0.83 of a core playing, 0.12 paused). First visits
// (firstVisitContext, precomputedContext) keep the system default, as a newcomer's browser has.
export async function launchBrowser({ motion = false } = {}) {
  const browser = await launchChromium();
  recordChromiumCpu(browser);
  const newContext = browser.newContext.bind(browser);
  browser.newContext = async (options) => {
    const context = await newContext({ reducedMotion: motion ? 'no-preference' : 'reduce', ...options });
    await context.addInitScript(storing, [tourDismissed, precomputedOff]);
    return context;
  };
  browser.newPage = async (options) => {
    const context = await browser.newContext(options);
    const page = await context.newPage();
    page.on('close', () => context.close().catch(() => {}));
    return page;
  };
  browser.firstVisitContext = newContext;
  return browser;
}

/** A context whose pages are a first visit: the tour starts by itself. */
export async function firstVisitContext(browser, options) {
  const context = await browser.firstVisitContext(options);
  await context.addInitScript(storing, [precomputedOff]);
  return context;
}

/** A context (tour dismissed) whose new sessions show the demo's precomputed analysis, as a visitor's do. */
export async function precomputedContext(browser, options) {
  const context = await browser.firstVisitContext(options);
  await context.addInitScript(storing, [tourDismissed]);
  return context;
}

// scripts/run-test-files.sh counts a file's Chromium CPU from this record: Chromium's renderer and
// GPU processes are not waited for by the browser process, so the file's own CPU misses them.
// Each line: a pid and its CPU ms so far, sampled every second (a closed page's renderer is gone
// at the end) and just before the browser closes; the runner keeps each pid's last figure.
function recordChromiumCpu(browser) {
  const file = process.env.ANECHOIC_CHROMIUM_CPU_FILE;
  if (!file) return;
  const last = new Map();
  const record = () => {
    const changed = chromiumProcesses().filter(({ pid, ms }) => last.get(pid) !== ms);
    for (const { pid, ms } of changed) last.set(pid, ms);
    if (changed.length) appendFileSync(file, changed.map(({ pid, ms }) => `${pid} ${Math.round(ms)}\n`).join(''));
  };
  const timer = setInterval(record, 1000);
  timer.unref();
  const close = browser.close.bind(browser);
  browser.close = async (...args) => {
    clearInterval(timer);
    record();
    return close(...args);
  };
}

function launchChromium() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM_PATH ?? '/usr/bin/chromium',
    headless: true,
    args: [
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--no-sandbox', '--disable-gpu',
      '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run',
      '--disable-quic',
    ], // playwright gives every launch a fresh, empty user data dir

  });
}

/** The preview server and a browser for one test file (stopApp ends both); motion: the walker plays on opening. */
export async function startApp({ motion = false } = {}) {
  return { server: await startServer(), browser: await launchBrowser({ motion }) };
}

export async function stopApp({ server, browser } = {}) {
  await browser?.close();
  server?.stop();
}

/**
 * Opens the app (in a browser or a context) and collects page errors; fails fast if the wasm core does not start.
 * motion: this page plays the walker whatever the file's startApp chose (a browser's pages only; a context has its own).
 */
export async function openApp(browserOrContext, url, { width = 1280, height = 720, motion } = {}) {
  const preference = motion === undefined ? {} : { reducedMotion: motion ? 'no-preference' : 'reduce' };
  const page = await browserOrContext.newPage({ viewport: { width, height }, ...preference });
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  page.on('console', (message) => { if (message.type() === 'error') errors.push(message.text()); });
  await page.goto(url);
  await page.waitForFunction(() => ['ready', 'failed'].includes(document.body.dataset.wasm), null, { timeout: 30_000 });
  const state = await page.evaluate(() => document.body.dataset.wasm);
  if (state !== 'ready') throw new Error(`wasm core failed to start: ${await page.textContent('#status')}`);
  // Started: the demo corpus (first visit) or the saved session is loaded.
  await page.waitForFunction(() => document.body.dataset.session, null, { timeout: 60_000 });
  return { page, errors };
}

/** Starts from nothing loaded: "Clear session". */
export async function clearApp(page) {
  await page.click('#clear-session');
  await page.waitForFunction(() => document.getElementById('file-summary').textContent === 'No files yet.');
}

/** Drops files onto an element the way a person does: a drop event with a DataTransfer. */
export async function dropFiles(page, selector, files) {
  const transfer = await page.evaluateHandle((list) => {
    const dt = new DataTransfer();
    for (const { name, text } of list) dt.items.add(new File([text], name, { type: 'text/plain' }));
    return dt;
  }, files);
  await page.dispatchEvent(selector, 'dragover', { dataTransfer: transfer });
  await page.dispatchEvent(selector, 'drop', { dataTransfer: transfer });
}

export async function screenshot(page, selector, name) {
  const buffer = await page.locator(selector).screenshot();
  mkdirSync(artifactsDir, { recursive: true });
  writeFileSync(join(artifactsDir, `${name}.png`), buffer);
  return PNG.sync.read(buffer);
}

/** Fraction of pixels whose colour differs by more than `threshold` (0..255, max over channels). */
export function changedFraction(a, b, threshold = 24) {
  if (a.width !== b.width || a.height !== b.height) throw new Error('screenshots differ in size');
  let changed = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(Math.abs(a.data[i] - b.data[i]), Math.abs(a.data[i + 1] - b.data[i + 1]), Math.abs(a.data[i + 2] - b.data[i + 2]));
    if (d > threshold) changed++;
  }
  return changed / (a.width * a.height);
}

/**
 * The image averaged over a grid of cells (the view's adaptive resolution can render the same
 * frame at 50-100% of the canvas size): comparable whatever the size each was drawn at.
 */
export function averagedCells(png, columns = 160) {
  const rows = Math.round((columns * png.height) / png.width);
  const out = { width: columns, height: rows, data: new Float64Array(columns * rows * 4) };
  for (let r = 0; r < rows; ++r)
    for (let c = 0; c < columns; ++c) {
      const [y0, y1] = [Math.floor((r * png.height) / rows), Math.floor(((r + 1) * png.height) / rows)];
      const [x0, x1] = [Math.floor((c * png.width) / columns), Math.floor(((c + 1) * png.width) / columns)];
      const o = (r * columns + c) * 4;
      for (let y = y0; y < y1; ++y)
        for (let x = x0; x < x1; ++x)
          for (let k = 0; k < 3; ++k) out.data[o + k] += png.data[(y * png.width + x) * 4 + k] / ((y1 - y0) * (x1 - x0));
    }
  return out;
}


/**
 * Text in the page's plots drawn under `min` px on screen: each SVG <text>'s font size times the
 * SVG's scale on screen (a plot scaled down to fit shrinks its text), and the legends' HTML text.
 * Returns [{text, size}] (empty: every plot's text is at least `min` px).
 */
export function smallPlotText(page, selector = 'figure.plot', min = 14) {
  return page.evaluate(([scope, limit]) => {
    const out = [];
    for (const figure of document.querySelectorAll(scope)) {
      if (!figure.getClientRects().length) continue; // in a hidden tab
      for (const text of figure.querySelectorAll('svg text')) {
        if (!text.textContent.trim()) continue;
        const m = text.getScreenCTM();
        const size = parseFloat(getComputedStyle(text).fontSize) * Math.sqrt(Math.abs(m.a * m.d - m.b * m.c));
        if (size < limit - 0.01) out.push({ text: text.textContent.trim().slice(0, 30), size: Math.round(size * 10) / 10 });
      }
      for (const el of figure.querySelectorAll('div, span')) {
        const own = [...el.childNodes].filter((n) => n.nodeType === Node.TEXT_NODE).map((n) => n.textContent.trim()).join(' ').trim();
        const size = parseFloat(getComputedStyle(el).fontSize);
        if (own && size < limit) out.push({ text: own.slice(0, 30), size });
      }
    }
    return out;
  }, [selector, min]);
}
