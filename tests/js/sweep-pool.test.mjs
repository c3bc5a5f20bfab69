// Fig. 1 on a pool of workers (web/sweep-pool.js): the rows are the same, to the bit, for 1, 2 and 3
// workers finishing their cells in any order, and equal to one baselineSweep call over every cell.
// The workers here run the sweep worker's handler in this process (the wasm module under Node),
// each answering after a random delay so that cells finish out of order.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { matrixFor, runSweepPool, sweepRows, sweepTasks } from '../../web/sweep-pool.js';
import { loadWasm } from '../support/wasm.mjs';

const wasm = await loadWasm();
const options = { restarts: 1, maxIterations: 8, seed: 1 };
const maxSources = 3;

// X of 10 small demo walks (100 rows x 100 samples), as the page's analysis builds it.
function demoMatrix() {
  const demo = { actors: 2, takes: 1 };
  const layout = wasm.demoCorpusLayout(demo);
  const motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
  try {
    const { X } = wasm.buildDataset(motions, layout.map((t) => t.name), {});
    return { rows: X.rows, cols: X.cols, data: X.data.slice() };
  } finally {
    for (const m of motions) m.delete();
  }
}

// A stand-in for a sweep-worker.js client: keeps the X it was sent, answers each cell later.
function fakeWorker(log, sent = [], holds = null) {
  let matrix = holds;
  return {
    async call(method, { X, options: cell }) {
      assert.equal(method, 'sweep');
      sent.push(Boolean(X));
      if (X) matrix = { ...X, data: X.data.slice() };
      assert.ok(matrix, 'a cell came before the matrix');
      await new Promise((resolve) => setTimeout(resolve, Math.random() * 20));
      log.push(cell);
      return { rows: sweepRows(wasm.baselineSweep(matrix, cell, null)) };
    },
  };
}

test('the pool gives the same Fig. 1 rows for 1, 2 and 3 workers as one baselineSweep call, warm-started or cold', async () => {
  const X = demoMatrix();
  for (const warmStart of [true, false]) {
    const settings = { ...options, warmStart };
    const direct = sweepRows(wasm.baselineSweep(X, { ...settings, minSources: 1, maxSources }, null));
    assert.equal(direct.length, 4 * maxSources);
    for (const size of warmStart ? [1, 2, 3] : [3]) { // cold: the cells are independent, as before
      const log = [];
      let calls = 0;
      const rows = await runSweepPool({ X, options: settings, maxSources, size, spawn: async () => fakeWorker(log), onRows: () => calls++ });
      assert.deepEqual(rows, direct, `pool of ${size}, warmStart ${warmStart}`);
      assert.equal(log.length, sweepTasks(maxSources, { warmStart }).length);
      assert.equal(calls, log.length, 'rows were not reported task by task');
    }
  }
  // Warm: each anechoic method's n = 2..3 is one task (the chain), cold: one task per cell.
  assert.equal(sweepTasks(3).length, 1 + 3 + 2 + 2);
  assert.equal(sweepTasks(3, { warmStart: false }).length, 1 + 3 * 3);
  assert.equal(sweepTasks(1).length, 1 + 1 + 2);
});

test('workers that hold X already are sent none; a lane beyond allowed() takes no task until it grows; the rows the same', async () => {
  const X = demoMatrix();
  const settings = { ...options, warmStart: true };
  const direct = sweepRows(wasm.baselineSweep(X, { ...settings, minSources: 1, maxSources }, null));
  // Two workers that hold this X (e.g. the main fit's, given the same matrix built again): no X sent.
  const sent = [];
  const held = [fakeWorker([], sent, X), fakeWorker([], sent, X)];
  const again = { ...X, data: X.data.slice() };
  for (const worker of held) assert.equal(matrixFor(worker, X), X, 'a new worker is sent X'); // as the fit's pool sent it
  const rebuilt = await runSweepPool({ X: again, options: settings, maxSources, size: 2, spawn: async () => held.shift() });
  assert.deepEqual(rebuilt, direct);
  assert.ok(sent.length > 0 && sent.every((x) => !x), `X was sent to a worker holding it: ${sent}`);
  // Another X is sent.
  const other = { ...X, data: X.data.map((v, i) => (i === 7 ? v + 1 : v)) };
  const worker = fakeWorker([]);
  assert.equal(matrixFor(worker, X), X);
  assert.equal(matrixFor(worker, again), null);
  assert.equal(matrixFor(worker, other), other);

  // One lane allowed until the third task has been taken, then two: the second worker starts only then.
  let allowed = 1;
  let notify = null;
  const log = [];
  const taken = [];
  let spawned = 0;
  const rows = await runSweepPool({
    X, options: settings, maxSources, size: 2,
    spawn: async () => {
      ++spawned;
      const inner = fakeWorker(log);
      return { call: (method, args, extra) => (taken.push(spawned), taken.length === 3 && ((allowed = 2), notify()), inner.call(method, args, extra)) };
    },
    allowed: () => allowed,
    changes: (callback) => ((notify = callback), () => (notify = () => {})),
  });
  assert.deepEqual(rows, direct);
  assert.equal(spawned, 2, 'the second lane never started');
  assert.deepEqual(taken.slice(0, 3), [1, 1, 1], 'a task was taken by a lane beyond allowed()');
  // With allowed() at 1 throughout, one worker does it all.
  let workers = 0;
  const alone = await runSweepPool({ X, options: settings, maxSources, size: 3, spawn: async () => (++workers, fakeWorker([])), allowed: () => 1 });
  assert.deepEqual(alone, direct);
  assert.equal(workers, 1);
});
