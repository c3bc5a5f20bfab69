// The real .wasm under Node: bindings convert arrays and errors, and the core computes.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadWasm } from '../support/wasm.mjs';
import { walkingFigureBvh, brokenBvh } from '../support/make-bvh.mjs';

const wasm = await loadWasm();

test('parseBvh returns a Motion handle with copies of its data', () => {
  const { motion, diagnostics } = wasm.parseBvh(walkingFigureBvh({ frames: 40 }), 'walk.bvh');
  assert.deepEqual(diagnostics, []);
  try {
    assert.equal(motion.frameCount, 40);
    assert.equal(motion.jointCount(), 9);
    assert.equal(motion.channelCount, 6 + 8 * 3);
    assert.ok(Math.abs(motion.frameTime - 1 / 30) < 1e-6);
    assert.deepEqual(motion.jointNames().slice(0, 3), ['Hips', 'LeftUpLeg', 'LeftLeg']);
    assert.deepEqual(Array.from(motion.jointParents()), [-1, 0, 1, 0, 3, 0, 5, 5, 5]);
    assert.deepEqual(Array.from(motion.jointOffsets().slice(3, 6)), [10, -5, 0]);
    const values = motion.channelValues();
    assert.equal(values.length, 40 * motion.channelCount);
    assert.equal(values[1], 97); // frame 0 root height 95 + 2 cos(0)
    const positions = motion.jointPositions();
    assert.equal(positions.length, 40 * 9 * 3);
    // Frame 0: hips at (0, 97, 0), left knee straight below the left hip.
    assert.deepEqual(Array.from(positions.slice(0, 3)), [0, 97, 0]);
    const knee = motion.framePositions(0).slice(6, 9);
    assert.ok(Math.abs(knee[0] - 10) < 1e-9 && Math.abs(knee[1] - 47) < 1e-9);
    // End sites follow the joints: 5 tips (two feet, head, two hands).
    assert.deepEqual(Array.from(motion.endSiteParents()), [2, 4, 6, 7, 8]);
    const withTips = motion.jointAndEndSitePositions();
    assert.equal(withTips.length, 40 * (9 + 5) * 3);
    const leftFoot = withTips.slice(9 * 3, 10 * 3); // frame 0: straight below the left knee
    assert.ok(Math.abs(leftFoot[0] - 10) < 1e-9 && Math.abs(leftFoot[1] - 2) < 1e-9);
    // A copy, not a view of the heap: it survives the handle.
    const again = wasm.readBvh(motion.toBvh(9), 'again.bvh');
    const written = again.channelValues();
    assert.ok(written.every((v, i) => v === values[i]), 'written values differ'); // === treats -0 as 0
    again.delete();
  } finally {
    motion.delete();
  }
});

test('a C++ exception arrives as a JS Error with the C++ message', () => {
  const { text, line, column } = brokenBvh();
  assert.throws(() => wasm.readBvh(text, 'broken.bvh'), (error) => {
    assert.ok(error instanceof Error);
    assert.ok(error.message.startsWith(`broken.bvh:${line}:${column}: error: `), error.message);
    assert.match(error.message, /'oops' is not a number/);
    return true;
  });
  const { motion } = wasm.parseBvh(walkingFigureBvh({ frames: 3 }), 'short.bvh');
  assert.throws(() => motion.framePositions(3), /frame 3 is outside 0..2/);
  motion.delete();
});

test('parseBvh reports a broken file as diagnostics, with no motion', () => {
  const { text, line, column } = brokenBvh();
  const { motion, diagnostics } = wasm.parseBvh(text, 'broken.bvh');
  assert.equal(motion, null);
  assert.equal(diagnostics.length, 1);
  assert.deepEqual(
    { severity: diagnostics[0].severity, file: diagnostics[0].file, line: diagnostics[0].line, column: diagnostics[0].column },
    { severity: 'error', file: 'broken.bvh', line, column },
  );
});

test('circularDelay (KissFFT in wasm) shifts a periodic signal by a fractional delay', () => {
  const n = 50;
  const delay = 2.5;
  const signal = Float64Array.from({ length: n }, (_, t) => Math.sin((2 * Math.PI * t) / n));
  const delayed = wasm.circularDelay(signal, delay);
  assert.ok(delayed instanceof Float64Array);
  for (let t = 0; t < n; ++t) assert.ok(Math.abs(delayed[t] - Math.sin((2 * Math.PI * (t - delay)) / n)) < 1e-12);
});

test('pca (Eigen SVD in wasm) recovers a rank-one matrix exactly', () => {
  const data = [1, 2, 3, 2, 4, 6, -1, -2, -3];
  const result = wasm.pca(data, 3, 3, 1);
  assert.ok(Math.abs(result.vaf - 1) < 1e-12);
  assert.equal(result.weights.rows, 3);
  assert.equal(result.sources.cols, 3);
  assert.throws(() => wasm.pca(data, 3, 3, 4), /between 1 and 3/);
  assert.throws(() => wasm.pca(data, 2, 3, 1), /needs 6 values, got 9/);
});
