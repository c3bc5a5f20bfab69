// FastICA through the bindings: the synchronous baseline the Analyse tab can show next to PCA.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadWasm } from '../support/wasm.mjs';

const wasm = await loadWasm();

const rowOf = (m, r) => m.data.subarray(r * m.cols, (r + 1) * m.cols);

test('fastIca spans the PCA subspace: same VAF as PCA, unit-variance sources, LS weights reconstruct', () => {
  const { X } = wasm.syntheticMixture({ rows: 30, sources: 3, harmonics: 5, maxDelay: 12, noise: 0.02, seed: 9 });
  for (const n of [1, 2, 3, 4]) {
    const ica = wasm.fastIca(X, { components: n, seed: 7 });
    const pca = wasm.pca(X.data, X.rows, X.cols, n);
    assert.ok(Math.abs(ica.vaf - pca.vaf) < 1e-6, `n = ${n}: FastICA ${ica.vaf} vs PCA ${pca.vaf}`);
    assert.ok(ica.vaf > 0 && ica.vaf <= 1);
    assert.deepEqual([ica.sources.rows, ica.sources.cols, ica.weights.rows, ica.weights.cols], [n, X.cols, X.rows, n]);
    assert.equal(ica.rowMeans.length, X.rows);
    assert.ok(ica.iterations >= 1);
    for (let j = 0; j < n; ++j) {
      const s = rowOf(ica.sources, j);
      const mean = s.reduce((a, v) => a + v, 0) / s.length;
      const variance = s.reduce((a, v) => a + (v - mean) ** 2, 0) / s.length;
      assert.ok(Math.abs(mean) < 1e-9, `source ${j} mean ${mean}`);
      assert.ok(Math.abs(variance - 1) < 1e-9, `source ${j} variance ${variance}`);
    }
    // X^ = weights * sources + row means gives the reported VAF.
    const Xhat = { rows: X.rows, cols: X.cols, data: new Float64Array(X.rows * X.cols) };
    for (let r = 0; r < X.rows; ++r)
      for (let t = 0; t < X.cols; ++t) {
        let v = ica.rowMeans[r];
        for (let j = 0; j < n; ++j) v += ica.weights.data[r * n + j] * ica.sources.data[j * X.cols + t];
        Xhat.data[r * X.cols + t] = v;
      }
    const byRow = wasm.vafByLabel(X, Xhat, new Int32Array(X.rows));
    assert.ok(Math.abs(byRow[0] - ica.vaf) < 1e-9, `${byRow[0]} vs ${ica.vaf}`);
  }
});

test('fastIca is deterministic for a seed', () => {
  const { X } = wasm.syntheticMixture({ rows: 20, sources: 2, seed: 4 });
  const a = wasm.fastIca(X, { components: 2, seed: 3 });
  const b = wasm.fastIca(X, { components: 2, seed: 3 });
  assert.deepEqual(a.sources.data, b.sources.data);
  assert.deepEqual(a.weights.data, b.weights.data);
});

test('fastIca refuses a bad component count or a rank-deficient X with a message', () => {
  const { X } = wasm.syntheticMixture({ rows: 10, sources: 2, seed: 5 });
  assert.throws(() => wasm.fastIca(X, { components: 0 }), /fastIca: components 0 must be between 1 and 10/);
  assert.throws(() => wasm.fastIca(X, { components: 11 }), /components 11 must be between 1 and 10/);
  // Four copies of one sine: rank 1 after removing row means.
  const cols = 50;
  const data = new Float64Array(4 * cols).map((_, i) => Math.sin((2 * Math.PI * (i % cols)) / cols));
  assert.throws(() => wasm.fastIca({ rows: 4, cols, data }, { components: 2 }), /rank below 2/);
  assert.throws(() => wasm.fastIca({ rows: 4, cols, data: data.subarray(1) }, { components: 1 }), /needs 200 values, got 199/);
});

test('pcaUnitRms: unit-RMS sources, the scale in the weights, the same X^ and VAF as pca; varianceAccountedFor agrees', () => {
  const { X } = wasm.syntheticMixture({ rows: 20, sources: 3, harmonics: 5, maxDelay: 8, noise: 0.05, seed: 4 });
  const n = 3;
  const plain = wasm.pca(X.data, X.rows, X.cols, n);
  const unit = wasm.pcaUnitRms(X, n);
  assert.equal(unit.vaf, plain.vaf);
  const rms = (row) => Math.sqrt(row.reduce((a, v) => a + v * v, 0) / row.length);
  for (let j = 0; j < n; ++j) assert.ok(Math.abs(rms(rowOf(unit.sources, j)) - 1) < 1e-12, `source ${j}`);
  // weights x sources is unchanged by the scaling.
  const product = (p) => Float64Array.from({ length: X.rows * X.cols }, (_, k) => {
    const r = Math.floor(k / X.cols), t = k % X.cols;
    let v = 0;
    for (let j = 0; j < n; ++j) v += p.weights.data[r * n + j] * p.sources.data[j * X.cols + t];
    return v;
  });
  const a = product(plain), b = product(unit);
  assert.ok(a.every((v, k) => Math.abs(v - b[k]) < 1e-9));
  // The same VAF from the X^ (product plus row means), by the core's definition.
  const means = Array.from({ length: X.rows }, (_, r) => rowOf(X, r).reduce((s, v) => s + v, 0) / X.cols);
  const Xhat = { rows: X.rows, cols: X.cols, data: b.map((v, k) => v + means[Math.floor(k / X.cols)]) };
  assert.ok(Math.abs(wasm.varianceAccountedFor(X, Xhat) - plain.vaf) < 1e-12);
  assert.equal(wasm.varianceAccountedFor(X, X), 1);
  assert.throws(() => wasm.varianceAccountedFor(X, { rows: 1, cols: X.cols, data: X.data.slice(0, X.cols) }), /shapes differ/);
});
