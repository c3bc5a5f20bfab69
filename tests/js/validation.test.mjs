// Leave-one-actor-out validation through the wasm binding (validateAcrossActors) and the native
// CLI (analyze --validate --json): the same numbers from the same files, and a JS Error that
// says why when the data cannot be validated. The page's pool (web/validation-pool.js): its cells
// computed one by one in 1, 2 or 3 workers, joined, give validateAcrossActors alone to the bit.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadWasm } from '../support/wasm.mjs';
import { runValidationPool } from '../../web/validation-pool.js';

const wasm = await loadWasm();
const nativeCli = fileURLToPath(new URL('../../build/native/anechoic', import.meta.url));
const fit = { restarts: 1, maxIterations: 10, seed: 1 };

// 3 actors x 5 styles x 1 take, as the page has them after analyse: X and per-sample labels.
function demoDataset() {
  // Sorted by name, the order in which the CLI reads a folder.
  const files = wasm.generateDemoCorpus({ actors: 3, takes: 1 }).sort((a, b) => (a.name < b.name ? -1 : 1));
  const motions = files.map(({ name, text }) => wasm.readBvh(text, name));
  try {
    const d = wasm.buildDataset(
      motions,
      files.map((f) => f.name),
      { dofs: 'paper' },
    );
    const labels = Array.from(d.sampleTrial, (t) => d.trials[t].label);
    return { files, d, actors: labels.map((l) => l.actor), styles: labels.map((l) => l.style) };
  } finally {
    for (const m of motions) m.delete();
  }
}

test('validateAcrossActors: held-out curves, chosen n and confusion matrix; the native CLI gives the same numbers', () => {
  const { files, d, actors, styles } = demoDataset();
  const options = { ...fit, minSources: 1, maxSources: 2, classifySources: 2, positive: true };
  let reports = 0;
  const v = wasm.validateAcrossActors(d.X, d.dofs.length, actors, styles, d.neutralStyle, options, () => {
    ++reports;
  });
  assert.equal(v.done, true, v.reason);
  assert.equal(v.by, 'actor');
  assert.deepEqual(v.groups, ['a01', 'a02', 'a03']);
  assert.deepEqual(
    v.curves.map((c) => c.method),
    ['pca', 'fastica', 'anechoic-positive'],
  );
  assert.deepEqual(Array.from(v.curves[2].n), [1, 2]);
  // (2 n x (3 folds + the in-sample fit)) for FastICA and the anechoic model, 4 PCA cells.
  assert.equal(reports, 2 * 2 * 4 + 4);
  for (const c of v.curves) for (const x of [...c.inSampleVaf, ...c.heldOutVaf]) assert.ok(x > 0.3 && x <= 1, `${c.method} ${x}`);
  assert.ok(v.curves[2].heldOutVaf[1] > v.curves[0].heldOutVaf[1], 'the anechoic model beats PCA on new actors at n = 2');
  assert.match(v.chosen.rule, /^n = [12]: the smallest n whose held-out VAF/);
  const c = v.classification;
  assert.deepEqual(c.styles, ['neutral', 'angry', 'fearful', 'happy', 'sad']);
  assert.equal(c.samples, 15);
  assert.equal(
    c.confusion.flat().reduce((a, b) => a + b, 0),
    15,
  );
  assert.equal(c.chance, 0.2);

  if (!existsSync(nativeCli)) return;
  const folder = mkdtempSync(join(tmpdir(), 'validate-'));
  try {
    for (const { name, text } of files) writeFileSync(join(folder, name), text);
    const args = ['analyze', folder, '--validate', '--validate-max', '2', '--sources', '2', '--positive', '--no-sweep', '--no-emotion'];
    const out = execFileSync(nativeCli, [...args, '--restarts', '1', '--iterations', '10', '--seed', '1', '--threads', '2', '--json', '--quiet'], {
      encoding: 'utf8',
      maxBuffer: 1 << 28,
    });
    const native = JSON.parse(out).validation;
    assert.equal(native.done, true, native.reason);
    assert.deepEqual(native.groups, v.groups);
    for (let m = 0; m < 3; ++m)
      for (const key of ['inSampleVaf', 'heldOutVaf'])
        for (let k = 0; k < 2; ++k)
          assert.ok(Math.abs(native.curves[m][key][k] - v.curves[m][key][k]) < 1e-9, `${native.curves[m].method} ${key} n = ${k + 1}: native ${native.curves[m][key][k]}, wasm ${v.curves[m][key][k]}`);
    assert.equal(native.chosen.n, v.chosen.n);
    assert.deepEqual(native.classification.confusion, c.confusion);
    assert.equal(native.classification.accuracy, c.accuracy);
  } finally {
    rmSync(folder, { recursive: true, force: true });
  }
});

test('validateAcrossActors says why it cannot run, and throws for bad arguments', () => {
  const { d, actors, styles } = demoDataset();
  const one = wasm.validateAcrossActors(d.X, d.dofs.length, actors.map(() => 'x'), styles, d.neutralStyle, fit, null);
  assert.equal(one.done, false);
  assert.equal(one.reason, 'leave-one-actor-out needs at least 2 actors; the files name 1 ("x")');
  const byTake = wasm.validateAcrossActors(d.X, d.dofs.length, actors.map(() => ''), styles, d.neutralStyle, { ...fit, groupBy: 'take' }, null);
  assert.match(byTake.reason, /15 of 15 samples come from files whose label names no take/);
  assert.throws(() => wasm.validateAcrossActors(d.X, 7, actors, styles, d.neutralStyle, fit, null), /validateAcrossActors: X has 150 rows, 7 DoFs/);
});

// A stand-in for a sweep-worker.js client: keeps the X it was sent, answers each call later (the
// sweep worker's validation handlers, on the real wasm in this process).
function fakeWorker(log) {
  let matrix = null;
  const held = (X) => {
    if (X) matrix = { ...X, data: X.data.slice() };
    assert.ok(matrix, 'a call came before the matrix');
    return matrix;
  };
  return {
    async call(method, { X, dofs, groups, actors, styles, neutral, options, index }) {
      await new Promise((resolve) => setTimeout(resolve, Math.random() * 10));
      log.push(method === 'validationCell' ? index : method);
      if (method === 'validationCells') return wasm.validationCells(held(X), dofs, groups, styles, options);
      if (method === 'validationCell') return { cell: wasm.validationCell(held(X), dofs, groups, styles, options, index) };
      assert.equal(method, 'validate');
      return { validation: wasm.validateAcrossActors(held(X), dofs, actors, styles, neutral, options, null) };
    },
  };
}

test('the validation\'s cells on a pool of 1, 2 or 3 workers, joined, are validateAcrossActors alone to the bit', async () => {
  const { d, actors, styles } = demoDataset();
  const options = { ...fit, minSources: 1, maxSources: 2, classifySources: 2, positive: true };
  const direct = wasm.validateAcrossActors(d.X, d.dofs.length, actors, styles, d.neutralStyle, options, null);
  assert.equal(direct.done, true, direct.reason);
  const { count } = wasm.validationCells(d.X, d.dofs.length, actors, styles, options);
  assert.equal(count, 2 * 2 * 4 + 4);
  const X = { rows: d.X.rows, cols: d.X.cols, data: d.X.data };
  for (const size of [1, 2, 3]) {
    const log = [];
    const workers = [];
    const reports = [];
    const validation = await runValidationPool({
      X, dofs: d.dofs.length, groups: actors, styles, neutral: d.neutralStyle, options, size, workers,
      spawn: async () => fakeWorker(log), onCells: (p) => reports.push(p),
    });
    assert.deepEqual(validation, direct, `pool of ${size}`);
    assert.equal(workers.length, size, 'every worker took cells');
    assert.deepEqual(log.filter(Number.isInteger).sort((a, b) => a - b), Array.from({ length: count }, (_, i) => i), 'each cell once');
    assert.deepEqual(reports.map((r) => r.done), Array.from({ length: count }, (_, i) => i + 1));
  }
  // Cells of another validation are refused by the join, naming the cell.
  const cells = Array.from({ length: count }, (_, i) => wasm.validationCell(d.X, d.dofs.length, actors, styles, options, i));
  assert.throws(() => wasm.validateAcrossActors(d.X, d.dofs.length, actors, styles, d.neutralStyle, { ...options, cells: cells.slice(1) }, null),
    new RegExp(`${count - 1} cells given to join, the validation has ${count}`));
  assert.throws(() => wasm.validationCell(d.X, d.dofs.length, actors, styles, options, count), new RegExp(`cell ${count} is not one of 0..${count - 1}`));
  // Data that cannot be validated: no cells, the reason, and the pool answers it without a cell.
  const one = wasm.validationCells(d.X, d.dofs.length, actors.map(() => 'x'), styles, options);
  assert.deepEqual(one, { count: 0, reason: 'leave-one-actor-out needs at least 2 actors; the files name 1 ("x")' });
  const log = [];
  const none = await runValidationPool({ X, dofs: d.dofs.length, groups: actors.map(() => 'x'), styles, neutral: d.neutralStyle, options, size: 2, spawn: async () => fakeWorker(log) });
  assert.equal(none.done, false);
  assert.equal(none.reason, one.reason);
  assert.deepEqual(none, wasm.validateAcrossActors(d.X, d.dofs.length, actors.map(() => 'x'), styles, d.neutralStyle, options, null), 'the core\'s own answer');
  assert.ok(!log.some(Number.isInteger), 'no cell was computed');
});
