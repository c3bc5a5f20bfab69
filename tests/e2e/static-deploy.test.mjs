// The production build (dist/) as a static site: served from a sub-path by a plain file server
// that sends no headers (tests/support/static-server.mjs), it starts with relative URLs only,
// carries its CSP in the page, cancels a fit without cross-origin isolation, works offline after
// the first visit (service worker), and announces a new deploy instead of hiding it.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { cpSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser, screenshot } from '../support/browser.mjs';
import { startStaticServer } from '../support/static-server.mjs';

const dist = fileURLToPath(new URL('../../dist/', import.meta.url));
let site;
let browser;
let server;
before(async () => {
  // A copy, so that the test can deploy a changed build over it.
  site = mkdtempSync(join(tmpdir(), 'anechoic-site-'));
  cpSync(dist, site, { recursive: true });
  server = await startStaticServer(site, '/courses/gait-lab/');
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
  if (site) rmSync(site, { recursive: true, force: true });
});

async function started(page) {
  await page.waitForFunction(() => ['ready', 'failed'].includes(document.body.dataset.wasm), null, { timeout: 60_000 });
  assert.equal(await page.evaluate(() => document.body.dataset.wasm), 'ready', await page.textContent('#status'));
  await page.waitForFunction(() => document.body.dataset.session, null, { timeout: 90_000 });
}

test('dist/ from a sub-path of a header-less static host: CSP in the page, cancel, offline, updates', async () => {
  const response = await fetch(server.url);
  assert.equal(response.headers.get('content-security-policy'), null, 'the static server must send no CSP');
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  const violations = [];
  await page.exposeFunction('reportViolation', (v) => violations.push(v));
  await page.addInitScript(() =>
    document.addEventListener('securitypolicyviolation', (e) => window.reportViolation(`${e.violatedDirective} ${e.blockedURI}`)));
  await page.goto(server.url);
  await started(page);
  assert.match(await page.textContent('#file-summary'), /^195 files: 195 loaded/);

  // Every request stayed under the sub-path (relative URLs: page, assets, workers, wasm).
  const outside = server.requests.filter((path) => !path.startsWith('/courses/gait-lab/'));
  assert.deepEqual(outside, []);
  assert.ok(server.requests.some((p) => p.endsWith('/wasm/anechoic.wasm')), 'the wasm came from the sub-path');

  // The policy is the page's own: a meta tag that refuses eval.
  const csp = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
  assert.match(csp, /default-src 'self'/);
  assert.doesNotMatch(csp, /'unsafe-eval'/);
  await page.evaluate(() => {
    const script = document.createElement('script');
    script.textContent = 'window.inlineRan = true';
    document.head.append(script);
  });
  assert.equal(await page.evaluate(() => window.inlineRan ?? false), false, 'an inline script ran');
  assert.ok(violations.some((v) => v.startsWith('script-src')), `no script-src violation reported: ${violations}`);
  assert.equal(await page.evaluate(() => globalThis.crossOriginIsolated), false);

  // Cancel without shared memory: the worker is restarted and the files reloaded.
  await page.click('#tab-analysis');
  await page.click('#run-analysis');
  await page.waitForFunction(() => document.body.dataset.analysis === 'running', null, { timeout: 20_000 });
  await page.click('#cancel-analysis');
  await page.waitForFunction(() => document.getElementById('analysis-status').textContent === 'Cancelled.', null, { timeout: 90_000 });
  await page.waitForFunction(() => document.body.dataset.analysis !== 'running', null, { timeout: 10_000 });
  assert.match(await page.textContent('#file-summary'), /^195 files: 195 loaded/);

  // Offline after the first visit: the service worker stored the whole build.
  await page.waitForFunction(() => document.body.dataset.offline === 'ready', null, { timeout: 30_000 });
  const manifest = JSON.parse(readFileSync(join(site, 'precache.json'), 'utf8'));
  const stored = () => page.evaluate(async () => (await (await caches.open('anechoic-lab')).keys()).length);
  for (const deadline = Date.now() + 60_000; (await stored()) < manifest.files.length + 1; ) {
    assert.ok(Date.now() < deadline, `the service worker stored ${await stored()} of ${manifest.files.length + 1} files`);
    await page.waitForTimeout(500);
  }
  assert.equal(await page.evaluate(() => Boolean(navigator.serviceWorker.controller)), true, 'no service worker controls the page');
  await context.setOffline(true);
  const requestsBefore = server.requests.length;
  const offline = await context.newPage();
  offline.on('pageerror', (error) => errors.push(error.message));
  await offline.goto(server.url);
  await started(offline);
  assert.match(await offline.textContent('#file-summary'), /^195 files: 195 loaded/);
  // The browser itself checks the service worker's script for an update on each navigation (the
  // spec's soft update); that check is not the page asking, and Playwright's offline emulation
  // does not cover it. Every request the page makes must be answered from the worker's store.
  const asked = server.requests.slice(requestsBefore).filter((path) => !path.endsWith('/sw.js'));
  assert.deepEqual(asked, [], 'offline, the server was still asked');
  await screenshot(offline, 'body', 'static-deploy-offline-1280x720');
  await offline.close();

  // A new deploy: online again, the old page is told, and a fresh visit gets the new build.
  const index = readFileSync(join(site, 'index.html'), 'utf8');
  writeFileSync(join(site, 'index.html'), index.replace('<title>', '<title>v2 · '));
  writeFileSync(join(site, 'precache.json'), JSON.stringify({ ...manifest, version: `${manifest.version}-v2` }));
  await context.setOffline(false);
  await page.evaluate(() => dispatchEvent(new Event('online')));
  await page.locator('#app-update').getByRole('button', { name: 'Reload' }).waitFor({ timeout: 30_000 });
  assert.match(await page.textContent('#app-update'), /new version/);
  await screenshot(page, 'body', 'static-deploy-update-announced');
  await page.locator('#app-update button').click();
  await started(page);
  assert.match(await page.title(), /^v2 · /, 'the reload got the stale page');
  assert.equal(await page.locator('#app-update').count(), 0);
  assert.deepEqual(errors, []);
  await context.close();
});
