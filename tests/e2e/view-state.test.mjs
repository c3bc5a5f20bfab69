// How the walk is shown travels with it: a share link restores the display mode, camera preset,
// travel and the playback speed (the link wrote the speed but did not restore it), and a link
// made from the opened page carries the same view again, and the foot lock of its walk (which the
// page that opens it uses for those slider values).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, stopApp, screenshot } from '../support/browser.mjs';
import { loadWasm, smallDemoModelJson } from '../support/wasm.mjs';
import { makeShareLink, readShareLink } from '../../web/exports/share-link.js';

let server;
let browser;
let model;
let lock;
before(async () => {
  ({ server, browser } = await startApp());
  const wasm = await loadWasm();
  model = smallDemoModelJson(wasm);
  const sender = wasm.synthesizerFromJson(model);
  lock = sender.lockEffect(sender.styles().map((s) => (s === 'angry' ? 0.5 : 0)));
  sender.delete();
});
after(() => stopApp({ server, browser }));

test('a share link restores display, camera, travel and playback speed', async () => {
  const view = { mode: 'points', view: 'front', inPlace: false, speed: 1.5, dotSize: 2, lines: true, pointJoints: null };
  const link = makeShareLink({ model, styles: { angry: 0.5 }, view, lock }, server.url);
  const page = await browser.newPage({ viewport: { width: 1280, height: 720 } });
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(link);
  await page.waitForFunction(() => document.body.dataset.session === 'shared', null, { timeout: 60_000 });
  await page.waitForFunction(() => document.body.dataset.synthStyles === 'angry-0.50');
  assert.equal(await page.inputValue('#speed'), '1.5');
  assert.equal(await page.textContent('#speed-label'), '1.50×');
  assert.equal(await page.isChecked('input[name=display][value=points]'), true);
  assert.equal(await page.isChecked('input[name=travel][value=travel]'), true);
  assert.equal(await page.isChecked('#dot-lines'), true);
  assert.equal(await page.inputValue('#dot-size'), '2');
  await screenshot(page, 'body', 'view-state-1-shared-link');

  // The stage itself holds that view: a link made here carries it unchanged.
  await page.click('#share-link');
  await page.waitForFunction(() => document.getElementById('share-output').dataset.link);
  const again = readShareLink(new URL(await page.locator('#share-output').getAttribute('data-link')).hash);
  assert.deepEqual(again.view, view);
  assert.deepEqual(again.styles, { happy: 0, angry: 0.5, sad: 0, fearful: 0 });
  // The page's walk of the link's values is the shared lock's: the lock it passes on is the one it got.
  assert.deepEqual([again.lock.rows, again.lock.cols], [lock.rows, lock.cols]);
  const received = readShareLink(new URL(link).hash).lock.data;
  assert.ok(again.lock.data.every((v, i) => Math.abs(v - received[i]) < 1e-9), 'the passed-on lock differs');

  // A person changes the speed: the next link has the new one.
  await page.locator('#speed').fill('0.5');
  assert.equal(await page.textContent('#speed-label'), '0.50×');
  const old = await page.locator('#share-output').getAttribute('data-link');
  await page.click('#share-link');
  await page.waitForFunction((first) => document.getElementById('share-output').dataset.link !== first, old);
  assert.equal(readShareLink(new URL(await page.locator('#share-output').getAttribute('data-link')).hash).view.speed, 0.5);
  assert.deepEqual(errors, []);
  await page.close();
});
