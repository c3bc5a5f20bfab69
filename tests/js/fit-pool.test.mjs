// The main fit's restarts on a pool of workers (web/fit-pool.js): each restart alone
// (separateRestart), joined by analyse's restartFits, gives the analysis of analyse alone to the bit,
// for 1 and 2 workers finishing their restarts in any order; so do the emotion model's
// cross-validation folds on the pool (web/emotion-cv-pool.js), joined by analyse's emotionCvFolds. The workers run the sweep worker's
// restart handler in this process (the real wasm under Node), each answering after a random delay.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { restartOptions, runRestartPool } from '../../web/fit-pool.js';
import { cvPieces, runEmotionCvPool } from '../../web/emotion-cv-pool.js';
import { loadWasm } from '../support/wasm.mjs';

const wasm = await loadWasm();

function demoMotions() {
  const demo = { actors: 2, takes: 1 };
  const layout = wasm.demoCorpusLayout(demo);
  return { motions: layout.map((_, i) => wasm.generateDemoMotion(demo, i)), names: layout.map((t) => t.name) };
}

// A stand-in for a sweep-worker.js client: keeps the X it was sent, answers each restart later.
function fakeWorker(log) {
  let matrix = null;
  return {
    async call(method, { X, options, restart }, { onProgress }) {
      assert.equal(method, 'restart');
      if (X) matrix = { ...X, data: X.data.slice() };
      assert.ok(matrix, 'a restart came before the matrix');
      await new Promise((resolve) => setTimeout(resolve, Math.random() * 20));
      log.push(restart);
      return { fit: wasm.separateRestart(matrix, options, restart, onProgress) };
    },
  };
}

test('restarts on a pool of 1 or 2 workers, joined by analyse, are analyse alone to the bit', async () => {
  const { motions, names } = demoMotions();
  try {
    for (const positive of [true, false]) {
      const settings = { sources: 3, positive, restarts: 3, maxIterations: 15, seed: 1 };
      const direct = wasm.analyse(motions, names, settings, null);
      const dataset = wasm.buildDataset(motions, names, settings);
      const X = { rows: dataset.X.rows, cols: dataset.X.cols, data: dataset.X.data.slice() };
      assert.deepEqual(X.data, direct.dataset.X.data, 'buildDataset gives analyse\'s X');
      for (const size of [1, 2]) {
        const log = [];
        let reports = 0;
        const fits = await runRestartPool({
          X, options: restartOptions(settings, dataset.selection), restarts: settings.restarts,
          workers: Array.from({ length: size }, () => fakeWorker(log)), onProgress: () => reports++,
        });
        assert.deepEqual([...log].sort(), [0, 1, 2]);
        assert.ok(reports > settings.restarts, 'no iteration was reported');
        const joined = wasm.analyse(motions, names, { ...settings, restartFits: fits }, null);
        assert.deepEqual(joined, direct, `pool of ${size}, positive ${positive}`);
      }
      // The session worker's dataset, built once for the pool (keepDataset) and used by the join.
      const kept = wasm.keepDataset(motions, names, settings);
      try {
        assert.deepEqual(kept.dataset(), direct.dataset, 'keepDataset gives analyse\'s dataset');
        const fits = await runRestartPool({ X, options: restartOptions(settings, dataset.selection), restarts: settings.restarts, workers: [fakeWorker([])] });
        assert.deepEqual(wasm.analyse(motions, names, { ...settings, restartFits: fits, keptDataset: kept }, null), direct, 'joined on the kept dataset');
      } finally {
        kept.delete();
      }
    }
  } finally {
    for (const m of motions) m.delete();
  }
});

test('restart fits that are not the fit\'s restarts are refused, naming why', () => {
  const { motions, names } = demoMotions();
  try {
    const settings = { sources: 2, positive: true, restarts: 2, maxIterations: 3, seed: 1 };
    const { X } = wasm.buildDataset(motions, names, settings);
    const first = wasm.separateRestart(X, settings, 0, null);
    assert.throws(() => wasm.separateRestart(X, settings, 2, null), /restart 2 is not one of 0\.\.1/);
    assert.throws(() => wasm.analyse(motions, names, { ...settings, restartFits: [first] }, null), /1 restart fits for 2 restarts/);
    assert.throws(() => wasm.analyse(motions, names, { ...settings, restartFits: [first, first] }, null), /restart fit 1 is not restart 1/);
    assert.throws(() => wasm.analyse(motions, names, { ...settings, sources: 3, restarts: 1, restartFits: [first] }, null), /not restart 0 of 3 sources/);
  } finally {
    for (const m of motions) m.delete();
  }
});

// A worker that honours the page's shared cancel flag as sweep-worker.js does: each iteration
// reported, then the restart goes on only while the flag is clear.
function cancellableWorker(flag, onIteration) {
  let matrix = null;
  return {
    async call(method, { X, options, restart, cancel }) {
      if (X) matrix = { ...X, data: X.data.slice() };
      const shared = new Int32Array(cancel);
      assert.equal(shared.buffer, flag.buffer, 'the restart was not given the cancel flag');
      await new Promise((resolve) => setTimeout(resolve, 1));
      return { fit: wasm.separateRestart(matrix, options, restart, (p) => (onIteration(p), !Atomics.load(shared, 0))) };
    },
  };
}

test('cancelled on the pool: the restarts stop at their next iteration and analyse shows the best model so far', async () => {
  const { motions, names } = demoMotions();
  try {
    const settings = { sources: 3, positive: true, restarts: 3, maxIterations: 40, seed: 1 };
    const dataset = wasm.buildDataset(motions, names, settings);
    const X = { rows: dataset.X.rows, cols: dataset.X.cols, data: dataset.X.data.slice() };
    const flag = new Int32Array(new SharedArrayBuffer(4));
    let iterations = 0;
    // Cancelled at the 5th iteration reported by any restart (restart 0's, on the first worker).
    const onIteration = () => ++iterations === 5 && Atomics.store(flag, 0, 1);
    const fits = await runRestartPool({
      X, options: restartOptions(settings, dataset.selection), restarts: settings.restarts, cancel: flag,
      workers: [cancellableWorker(flag, onIteration), cancellableWorker(flag, onIteration)],
    });
    const stops = fits.map((f) => f.stop);
    assert.ok(stops.includes('cancelled'), `no restart was cancelled: ${stops}`);
    assert.ok(fits.every((f) => f.history.length < settings.maxIterations), 'a restart ran on after the flag');
    const joined = wasm.analyse(motions, names, { ...settings, restartFits: fits }, null);
    assert.equal(joined.cancelled, true);
    assert.ok(joined.separation.vaf > 0.5 && joined.separation.vaf < 1, `best model so far: VAF ${joined.separation.vaf}`);
  } finally {
    for (const m of motions) m.delete();
  }
});

test('the pieces of the folds tile them once, two per worker', () => {
  for (const [folds, size] of [[195, 2], [195, 3], [7, 8], [1, 4]]) {
    const pieces = cvPieces(folds, size);
    assert.equal(pieces.length, Math.min(folds, 2 * size));
    assert.deepEqual(pieces.flatMap((p) => Array.from({ length: p.count }, (_, i) => p.first + i)), Array.from({ length: folds }, (_, i) => i));
    assert.ok(pieces.every((p) => p.count >= 1));
  }
});

// A stand-in for a sweep-worker.js client answering the emotion model's folds later, in any order.
function foldWorker(log) {
  return {
    async call(method, { trials, first, count }) {
      assert.equal(method, 'emotionCvFolds');
      await new Promise((resolve) => setTimeout(resolve, Math.random() * 20));
      log.push(first);
      return { folds: wasm.emotionCvFolds(trials, first, count) };
    },
  };
}

test('the emotion model\'s cross-validation folds on a pool of 1, 2 or 3 workers, joined by analyse, are analyse alone to the bit', async () => {
  const { motions, names } = demoMotions();
  try {
    for (const actorOffsets of [false, true]) {
      const settings = { sources: 3, positive: true, restarts: 2, maxIterations: 10, seed: 1, actorOffsets, synthesis: true };
      const direct = wasm.analyse(motions, names, settings, null);
      assert.equal(direct.emotionFitted, true, direct.emotionReason);
      const kept = wasm.keepDataset(motions, names, settings);
      try {
        const dataset = kept.dataset();
        const X = { rows: dataset.X.rows, cols: dataset.X.cols, data: dataset.X.data.slice() };
        const restartFits = await runRestartPool({ X, options: restartOptions(settings, dataset.selection), restarts: settings.restarts, workers: [fakeWorker([])] });
        const { trials, reason } = kept.emotionTrials({ ...settings, restartFits });
        assert.equal(reason, '');
        assert.deepEqual(Array.from(trials.weights), Array.from(direct.emotionTrials.weights.data), 'the trials are analyse\'s');
        assert.deepEqual(trials.folds, direct.emotionTrials.folds);
        const folds = wasm.emotionCvFoldCount(trials);
        assert.equal(folds, 10, 'one fold per walk');
        for (const size of [1, 2, 3]) {
          const log = [];
          const emotionCvFolds = await runEmotionCvPool({ trials, folds, size, spawn: async () => foldWorker(log) });
          assert.equal(log.length, Math.min(folds, 2 * size));
          const joined = wasm.analyse(motions, names, { ...settings, restartFits, keptDataset: kept, emotionCvFolds }, null);
          assert.deepEqual(joined, direct, `pool of ${size}, actor offsets ${actorOffsets}`);
        }
        // Pieces that do not tile the folds are refused, naming the fold.
        const pieces = await runEmotionCvPool({ trials, folds, size: 2, spawn: async () => foldWorker([]) });
        assert.throws(() => wasm.analyse(motions, names, { ...settings, restartFits, emotionCvFolds: pieces.slice(1) }, null),
          /cross-validation fold 0 is given 0 times, not once/);
        assert.deepEqual(wasm.fitEmotionModel({ ...trials, cvFolds: pieces }).model, wasm.fitEmotionModel(trials).model, 'fitEmotionModel joins them too');
      } finally {
        kept.delete();
      }
    }
  } finally {
    for (const m of motions) m.delete();
  }
});
