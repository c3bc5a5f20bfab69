// The guided tour: on a first visit it starts by itself and walks through the data, the sources,
// Fig. 1, Fig. 2 and the sliders, each step opening its tab and outlining the live control it
// explains; Back/Next/Done, Escape and "Skip the tour" work from the keyboard; once finished or
// skipped it never starts by itself again (a reload shows none); the Tour button starts it again.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, stopApp, openApp, clearApp, firstVisitContext, screenshot } from '../support/browser.mjs';

let app;
before(async () => (app = await startApp()));
after(() => stopApp(app));

const step = (page) => page.evaluate(() => {
  const card = document.getElementById('tour');
  if (!card) return null;
  const target = document.querySelector('.tour-target');
  const box = target?.getBoundingClientRect();
  const inView = Boolean(box) && box.bottom > 0 && box.top < innerHeight && box.right > 0 && box.left < innerWidth;
  const cardBox = card.getBoundingClientRect();
  return {
    count: card.querySelector('#tour-count').textContent,
    title: card.querySelector('#tour-title').textContent,
    words: card.querySelector('#tour-text').textContent.split(/\s+/).length,
    tab: document.querySelector('[role=tab][aria-selected=true]').id,
    target: target?.id || target?.className.replace(' tour-target', ''),
    inView,
    cardInView: cardBox.top >= 0 && cardBox.bottom <= innerHeight && cardBox.left >= 0 && cardBox.right <= innerWidth,
    focus: document.activeElement.id,
  };
});

const expected = [
  ['The data', 'tab-files', 'table-scroll'],
  ['The sources', 'tab-analysis', 'run-analysis'],
  ['Fig. 1: how many sources', 'tab-analysis', 'run-analysis'],
  ['Fig. 2: the delays', 'tab-analysis', 'run-analysis'],
  ['The sliders', 'tab-analysis', 'styles-start'],
];

for (const [width, height] of [[1280, 720], [390, 844]]) {
  test(`first visit at ${width}x${height}: the tour starts, five steps point at live controls, never again once done`, async () => {
    const context = await firstVisitContext(app.browser, { viewport: { width, height } });
    const { page, errors } = await openApp(context, app.server.url, { width, height });
    await page.waitForSelector('#tour', { timeout: 10_000 });
    for (let i = 0; i < expected.length; ++i) {
      const [title, tab, target] = expected[i];
      const s = await step(page);
      assert.deepEqual({ count: s.count, title: s.title, tab: s.tab, target: s.target },
        { count: `Step ${i + 1} of 5`, title, tab, target }, `step ${i + 1}`);
      assert.ok(s.inView && s.cardInView, `step ${i + 1}: the target or the card is off screen`);
      assert.ok(s.words >= 12 && s.words <= 45, `step ${i + 1}: ${s.words} words`);
      assert.equal(s.focus, 'tour-next', 'the keyboard is on Next');
      await screenshot(page, 'body', `tour-${width}x${height}-step${i + 1}`);
      await page.keyboard.press('Enter'); // Next (Done on the last step)
    }
    assert.equal(await step(page), null, 'Done closes the tour');
    assert.equal(await page.evaluate(() => document.querySelectorAll('.tour-target').length), 0);
    assert.equal(await page.evaluate(() => localStorage.getItem('anechoic-lab.tour')), 'dismissed');
    // A visit that would start it (no session to restore) now does not.
    await clearApp(page);
    await page.reload();
    await page.waitForFunction(() => document.body.dataset.session, null, { timeout: 60_000 });
    assert.equal(await page.evaluate(() => document.body.dataset.session), 'new');
    await page.waitForTimeout(500);
    assert.equal(await step(page), null, 'the tour started again after it was done');
    // The Tour button starts it again; Back goes back; Escape closes it.
    await page.click('#tour-start');
    assert.equal((await step(page)).count, 'Step 1 of 5');
    assert.equal(await page.isDisabled('#tour-back'), true);
    await page.click('#tour-next');
    await page.click('#tour-back');
    assert.equal((await step(page)).count, 'Step 1 of 5');
    await page.keyboard.press('Escape');
    assert.equal(await step(page), null);
    assert.equal(await page.evaluate(() => document.activeElement.id), 'tour-start', 'focus goes back to the Tour button');
    assert.deepEqual(errors, []);
    await context.close();
  });
}

test('"Skip the tour" on a first visit: gone, and not shown on the next visit', async () => {
  const context = await firstVisitContext(app.browser, { viewport: { width: 1280, height: 720 } });
  const { page, errors } = await openApp(context, app.server.url);
  await page.waitForSelector('#tour', { timeout: 10_000 });
  await page.click('#tour-skip');
  assert.equal(await step(page), null);
  await clearApp(page); // the next visit starts afresh, as a first one would
  const again = await context.newPage();
  await again.goto(app.server.url);
  await again.waitForFunction(() => document.body.dataset.session, null, { timeout: 60_000 });
  assert.equal(await again.evaluate(() => document.body.dataset.session), 'new');
  await again.waitForTimeout(500);
  assert.equal(await step(again), null, 'the skipped tour started on the next visit');
  assert.deepEqual(errors, []);
  await context.close();
});
