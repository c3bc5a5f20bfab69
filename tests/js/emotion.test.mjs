// The emotion model through the wasm module: trials made in JS from a known model (a_0, sparse C),
// fitted with cross-validation; the gamma path for the heat map; features in words; delays.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadWasm } from '../support/wasm.mjs';

const wasm = await loadWasm();

// Deterministic draws (xorshift32) and a rough normal (sum of uniforms).
function draws(seed) {
  let x = seed >>> 0 || 1;
  const uniform = () => { x ^= x << 13; x >>>= 0; x ^= x >>> 17; x ^= x << 5; x >>>= 0; return x / 2 ** 32; };
  const normal = () => { let s = 0; for (let i = 0; i < 12; i++) s += uniform(); return s - 6; };
  return { uniform, normal };
}

// 2 DoFs (elbow, knee) x 2 sources. angry raises the elbow (both sources +50%), sad lowers the
// knee's first source (-0.5); happy has no effect. Unbalanced counts.
const dofNames = ['elbow_l', 'knee_l'];
const a0 = [1.0, 0.6, 2.0, 0.4];
const effects = { neutral: [0, 0, 0, 0], angry: [0.5, 0.3, 0, 0], sad: [0, 0, -0.5, 0], happy: [0, 0, 0, 0] };
const counts = { neutral: 6, angry: 4, sad: 8, happy: 5 };
function makeTrials(noise, seed) {
  const { normal } = draws(seed);
  const weights = [];
  const styles = [];
  for (const [style, n] of Object.entries(counts)) {
    for (let i = 0; i < n; i++) {
      for (let p = 0; p < 4; p++) weights.push(a0[p] + effects[style][p] + noise * normal());
      styles.push(style);
    }
  }
  return { weights: Float64Array.from(weights), trials: styles.length, dofs: 2, sources: 2, styles, neutral: 'neutral' };
}

test('fitEmotionModel recovers the known effects and returns the gamma path', () => {
  const fit = wasm.fitEmotionModel(makeTrials(0.02, 7));
  assert.equal(fit.crossValidated, true);
  assert.equal(fit.solver.solver, 'closed form');
  assert.ok(fit.solver.maxKktViolation < 1e-12);
  const { model, path } = fit;
  assert.deepEqual(model.styles, ['angry', 'sad', 'happy']);
  assert.deepEqual(Array.from(model.trialsPerStyle), [6, 4, 8, 5]);
  assert.equal(model.styleEffects.rows, 4);
  assert.equal(model.styleEffects.cols, 3);
  const C = (p, k) => model.styleEffects.data[p * 3 + k];
  assert.ok(C(0, 0) > 0.4 && C(1, 0) > 0.2, 'angry raises both elbow weights');
  assert.ok(C(2, 1) < -0.4, 'sad lowers the first knee weight');
  for (let p = 0; p < 4; p++) assert.ok(Math.abs(C(p, 2)) < 0.05, 'happy has at most tiny entries');
  for (let p = 0; p < 4; p++) assert.ok(Math.abs(model.neutralWeights[p] - a0[p]) < 0.05);
  // The path: descending gammas from gammaMax (C = 0) with one C per gamma and CV errors.
  assert.equal(path.gammas.length, 40);
  assert.equal(path.gammas[0], path.gammaMax);
  assert.equal(path.nonZeroCounts[0], 0);
  assert.equal(path.styleEffects.length, 40);
  assert.equal(path.neutralWeights.length, 40);
  assert.deepEqual([...path.neutralWeights[path.selectedIndex]], [...model.neutralWeights], 'a_0 at the chosen gamma');
  assert.equal(path.cvError.length, 40);
  assert.equal(path.selectedIndex, path.minimumIndex);
  assert.equal(model.gamma, path.gammas[path.selectedIndex]);
  assert.ok(path.cvError[path.selectedIndex] < path.cvError[0] / 10);
  for (let i = 1; i < 40; i++) assert.ok(path.gammas[i] < path.gammas[i - 1]);
});

test('a user gamma at gammaMax gives C = 0; actor offsets use coordinate descent', () => {
  const trials = makeTrials(0.02, 8);
  const probe = wasm.fitEmotionModel({ ...trials, gamma: 0 });
  assert.equal(probe.crossValidated, false);
  assert.equal(probe.path.cvError.length, 0);
  const atMax = wasm.fitEmotionModel({ ...trials, gamma: probe.path.gammaMax });
  assert.equal(atMax.model.nonZeroCount, 0);
  const actors = trials.styles.map((_, i) => `actor${i % 3}`);
  const withActors = wasm.fitEmotionModel({ ...trials, actors, actorOffsets: true, selection: 'oneStandardError' });
  assert.equal(withActors.solver.solver, 'coordinate descent');
  assert.equal(withActors.solver.converged, true, withActors.solver.stopReason);
  assert.equal(withActors.model.actorOffsets.cols, 3);
  assert.equal(withActors.path.selectedIndex, withActors.path.oneStandardErrorIndex);
  // Folds of one trial each are leave-one-trial-out.
  const loo = wasm.fitEmotionModel(trials);
  const folded = wasm.fitEmotionModel({ ...trials, folds: trials.styles.map((_, i) => `t${i}`) });
  assert.deepEqual(Array.from(folded.path.cvError), Array.from(loo.path.cvError));
});

test('emotionFeatures describes the non-zero changes in words', () => {
  const { model } = wasm.fitEmotionModel({ ...makeTrials(0.02, 9), selection: 'oneStandardError' });
  const features = wasm.emotionFeatures(model, { dofNames });
  assert.equal(features.styles.length, 3);
  const angryElbow = features.styles[0].dofs[0];
  assert.equal(angryElbow.name, 'elbow_l');
  assert.equal(angryElbow.sign, 1);
  // Neutral amplitude |(1, 0.6)| = 1.166; angry |(1.5, 0.9)| = 1.749: +50%.
  assert.ok(Math.abs(angryElbow.changePercent - 50) < 5, String(angryElbow.changePercent));
  assert.match(features.description[0], /^angry: elbow_l amplitude \+\d+% \(\+0\.\d°\)/);
  assert.match(features.description[1], /^sad: knee_l amplitude -\d+%/);
  const withGram = wasm.emotionFeatures(model, { dofNames, gram: [1, 0, 0, 1, 1, 0, 0, 1] });
  assert.equal(withGram.styles[0].dofs[0].changePercent, angryElbow.changePercent);
  assert.throws(() => wasm.emotionFeatures(model, { dofNames, gram: [1, 0, 0] }), /gram needs dofs x sources x sources = 8 values \(or that per style, neutral first\), got 3/);
});

test('emotionDelayStatistics reports circular means and style independence', () => {
  const { normal } = draws(3);
  const styles = [];
  const delays = [];
  for (const style of ['neutral', 'happy', 'sad']) {
    for (let i = 0; i < 6; i++) {
      styles.push(style);
      delays.push(49 + normal() * 0.5, 5 + normal() * 0.5); // feature 0 straddles the half-cycle
    }
  }
  const stats = wasm.emotionDelayStatistics({ delays, trials: 18, features: 2, period: 100, styles, neutral: 'neutral', sources: 1 });
  assert.equal(stats.styles[0].style, 'neutral');
  assert.ok(Math.abs(Math.abs(stats.styles[0].mean[0]) - 49) < 1.5, String(stats.styles[0].mean[0]));
  assert.ok(stats.styles[0].spread[0] < 1.5);
  assert.equal(stats.styleIndependent, true);
  assert.match(stats.summary, /look style-independent/);
});

test('bad input arrives as a JS Error naming the problem', () => {
  const trials = makeTrials(0.02, 10);
  assert.throws(() => wasm.fitEmotionModel({ ...trials, neutral: 'calm' }), /no trial has the neutral style 'calm'/);
  assert.throws(() => wasm.fitEmotionModel({ ...trials, weights: undefined }), /options\.weights is required/);
  assert.throws(() => wasm.fitEmotionModel({ ...trials, selection: 'best' }), /selection must be 'minimum' or 'oneStandardError'/);
  assert.throws(() => wasm.fitEmotionModel({ ...trials, actorOffsets: true }), /actor offsets need one actor label per trial/);
});
