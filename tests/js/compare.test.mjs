// The compare view's bindings: rank-n PCA reconstruction and the reconstructed walks of one
// trial (original, anechoic, PCA) on a small demo corpus analysed in the module.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { loadWasm } from '../support/wasm.mjs';

let wasm;
let motions;
let names;
let result;
const demo = { actors: 1, takes: 2 };
const quick = { sources: 3, positive: true, restarts: 1, maxIterations: 15, seed: 5, fitEmotions: false };

// The rows of one sample (DoFs x samples) of a row-major matrix.
function sampleRows(matrix, sample, dofs) {
  const { cols } = matrix;
  return { rows: dofs, cols, data: matrix.data.slice(sample * dofs * cols, (sample + 1) * dofs * cols) };
}

function rms(a, b) {
  let sum = 0;
  for (let i = 0; i < a.length; ++i) sum += (a[i] - b[i]) ** 2;
  return Math.sqrt(sum / a.length);
}

before(async () => {
  wasm = await loadWasm();
  const layout = wasm.demoCorpusLayout(demo);
  names = layout.map((t) => t.name);
  motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
  result = wasm.analyse(motions, names, quick, null);
});

test('pcaReconstruction: rank-n X^ whose VAF is the analysis\' PCA VAF', () => {
  const { X } = result.dataset;
  const Xhat = wasm.pcaReconstruction(X, 3);
  assert.equal(Xhat.rows, X.rows);
  assert.equal(Xhat.cols, X.cols);
  const [vaf] = wasm.vafByLabel(X, Xhat, new Int32Array(X.rows));
  assert.ok(Math.abs(vaf - result.pca.vaf) < 1e-9, `${vaf} vs ${result.pca.vaf}`);
  assert.throws(() => wasm.pcaReconstruction(X, 0), Error);
});

test('reconstructCycle: X^ = X is the original cycle; anechoic X^ stays closer to it than PCA', () => {
  const dofs = result.dataset.dofs.length;
  const trial = 3;
  const { firstSample } = result.dataset.trials[trial];
  const X = sampleRows(result.dataset.X, firstSample, dofs);
  const anechoic = sampleRows(result.separation.reconstruction, firstSample, dofs);
  const pca = sampleRows(wasm.pcaReconstruction(result.dataset.X, 3), firstSample, dofs);
  const r = wasm.reconstructCycle(motions[trial], names[trial], { dofs: 'paper', samples: 100, selection: 'middle' }, 0, [X, anechoic, pca]);
  const points = motions[trial].jointCount() + motions[trial].endSiteParents().length;
  assert.equal(r.frameCount, r.endFrame - r.startFrame);
  assert.equal(r.original.length, r.frameCount * points * 3);
  assert.equal(r.reconstructions.length, 3);
  assert.deepEqual(Array.from(r.applied), new Array(dofs).fill(1));
  assert.ok(Math.abs(r.frameTime - motions[trial].frameTime) < 1e-12);
  // The trial's rows of X, measured again.
  assert.ok(rms(r.measured.data, X.data) < 1e-9);
  assert.ok(rms(r.reconstructions[0], r.original) < 1e-6, 'X^ = X gives the original walk');
  const anechoicError = rms(r.reconstructions[1], r.original), pcaError = rms(r.reconstructions[2], r.original);
  assert.ok(anechoicError > 0, 'the anechoic walk is a reconstruction, not a copy');
  assert.ok(pcaError > anechoicError, `PCA ${pcaError} vs anechoic ${anechoicError} (file units)`);
  assert.ok(result.pca.vafPerTrial[trial] < result.vafPerTrial[trial]);
});

test('reconstructCycle refuses a bad request with the reason', () => {
  const dofs = result.dataset.dofs.length;
  const X = sampleRows(result.dataset.X, 0, dofs);
  assert.throws(() => wasm.reconstructCycle(motions[0], names[0], {}, 1, [X]), /outside 0\.\.0/);
  assert.throws(() => wasm.reconstructCycle(motions[0], names[0], {}, 0, [{ rows: 2, cols: 100, data: new Float64Array(200) }]), /expected 10 x 100/);
  assert.throws(() => wasm.reconstructCycle(motions[0], names[0], { selection: 'whole clip' }, 0, []), /whole clips/);
});
