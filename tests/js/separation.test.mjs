// The anechoic fit through the wasm bindings, on data made exactly from the model.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadWasm } from '../support/wasm.mjs';

const wasm = await loadWasm();

test('separate fits ground truth and reports progress, history and copies', () => {
  const { X } = wasm.syntheticMixture({ rows: 60, sources: 3, harmonics: 6, positive: true, maxDelay: 15, noise: 0.01, seed: 2 });
  const seen = [];
  const fit = wasm.separate(X, { sources: 3, positive: true, bandLimit: 12, maxDelay: 25, restarts: 3, maxIterations: 200, seed: 42 },
    (p) => { seen.push(p); return true; });
  assert.ok(fit.vaf >= 0.99, `VAF ${fit.vaf}`);
  assert.equal(fit.weights.rows, 60);
  assert.equal(fit.weights.cols, 3);
  assert.ok(fit.weights.data instanceof Float64Array);
  assert.ok(fit.weights.data.every((w) => w >= 0));
  assert.equal(fit.reconstruction.cols, 100);
  assert.equal(fit.sources.samples.rows, 3);
  // The sources' coefficients in the model file's form (per source re, im pairs, harmonics 0..K),
  // giving the sampled signals by s_j(t) = (1/P) (Re S_j(0) + 2 sum_k Re(S_j(k) e^{2 pi i k t / P})).
  const { period, bandLimit, coefficients, samples } = fit.sources;
  assert.equal(coefficients.length, 3);
  let largest = 0;
  coefficients.forEach((row, j) => {
    assert.equal(row.length, 2 * (bandLimit + 1));
    for (let t = 0; t < period; ++t) {
      let sum = row[0];
      for (let k = 1; k <= bandLimit; ++k) {
        const angle = (2 * Math.PI * k * t) / period;
        sum += 2 * (row[2 * k] * Math.cos(angle) - row[2 * k + 1] * Math.sin(angle));
      }
      largest = Math.max(largest, Math.abs(sum / period - samples.data[j * samples.cols + t]));
    }
  });
  assert.ok(largest < 1e-9, `sources from their coefficients differ from the samples by ${largest}`);
  assert.equal(fit.vafDefinition, '1 - ||X - X^||^2 / ||X - row means||^2');
  assert.ok(seen.length >= fit.history.length);
  for (let t = 1; t < fit.history.length; t++)
    assert.ok(fit.history[t].cost <= fit.history[t - 1].cost * (1 + 1e-12));
  // Every entry is an iteration (-1) or a kept source replacement (a source index).
  assert.ok(fit.history.every((h) => Number.isInteger(h.replacedSource) && h.replacedSource >= -1 && h.replacedSource < 3));
  const byRow = wasm.vafByLabel(X, fit.reconstruction, Array.from({ length: 60 }, (_, i) => i % 4));
  assert.equal(byRow.length, 4);
});

test('progress returning false cancels; bad options become JS Errors', () => {
  const { X } = wasm.syntheticMixture({ rows: 20, sources: 2, seed: 3 });
  const fit = wasm.separate(X, { sources: 2, maxIterations: 50, tolerance: 0, restarts: 1 }, (p) => p.iteration < 2);
  assert.equal(fit.stopReason, 'cancelled');
  assert.equal(fit.history.length, 3);
  assert.throws(() => wasm.separate(X, { sources: 40 }, null), /sources = 40 must be between 1 and/);
});

test('baselineSweep gives the Fig. 1 table with progress; crossValidateSources gives held-out VAF', () => {
  const { X } = wasm.syntheticMixture({ rows: 40, sources: 2, harmonics: 4, positive: true, maxDelay: 10, noise: 0.01, seed: 5 });
  const seen = [];
  const sweep = wasm.baselineSweep(X, { minSources: 1, maxSources: 3, methods: ['pca', 'fastica', 'anechoic-positive'], bandLimit: 8,
    maxDelay: 20, restarts: 2, maxIterations: 40 }, (p) => { seen.push(p); return true; });
  assert.deepEqual(Array.from(sweep.sources), [1, 2, 3]);
  assert.deepEqual(sweep.methods, ['pca', 'fastica', 'anechoic-positive']);
  assert.equal(sweep.cancelled, false);
  for (let c = 0; c < 3; c++) assert.ok(Math.abs(sweep.vaf[0][c] - sweep.vaf[1][c]) < 1e-9);
  assert.ok(sweep.vaf[2][1] > 0.999, `anechoic n=2 VAF ${sweep.vaf[2][1]}`);
  assert.ok(sweep.vaf[2][1] > sweep.vaf[0][1]);
  assert.equal(seen.filter((p) => p.iteration < 0).length, 9);
  assert.throws(() => wasm.baselineSweep(X, { methods: ['svd'] }, null), /unknown method "svd"/);
  const cancelled = wasm.baselineSweep(X, { maxSources: 3 }, (p) => p.cell < 2);
  assert.equal(cancelled.cancelled, true);
  assert.ok(Number.isNaN(cancelled.vaf[3][2]));

  const trials = Array.from({ length: 40 }, (_, i) => Math.floor(i / 4));
  const cv = wasm.crossValidateSources(X, trials, { folds: 5, minSources: 2, maxSources: 2, positive: true, bandLimit: 8, maxDelay: 20,
    restarts: 2, maxIterations: 40 }, null);
  assert.deepEqual(Array.from(cv.sources), [2]);
  assert.ok(cv.heldOutVaf[0] > 0.99, `held-out VAF ${cv.heldOutVaf[0]}`);
  assert.equal(cv.foldOfTrial.length, 10);
});
