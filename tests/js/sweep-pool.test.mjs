// Fig. 1 on a pool of workers (web/sweep-pool.js): the rows are the same, to the bit, for 1, 2 and 3
// workers finishing their cells in any order, and equal to one baselineSweep call over every cell.
// The workers here run the sweep worker's handler in this process (the wasm module under Node),
// each answering after a random delay so that cells finish out of order.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { runSweepPool, sweepRows, sweepTasks } from '../../web/sweep-pool.js';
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
function fakeWorker(log) {
  let matrix = null;
  return {
    async call(method, { X, options: cell }) {
      assert.equal(method, 'sweep');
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
