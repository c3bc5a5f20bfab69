// The Analyse tab's progress (web/panels/analysis-progress.js): one bar over every stage that
// never goes back, and a VAF only when it means something.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createAnalysisProgress, stageWeights } from '../../web/panels/analysis-progress.js';

// The worker's messages for 3 starts, the second running past maxIterations (source replacement).
function messages() {
  const out = [{ stage: 'dataset' }, { stage: 'separation' }];
  for (const [restart, iterations] of [[0, 40], [1, 170], [2, 60]])
    for (let iteration = 0; iteration <= iterations; ++iteration) out.push({ stage: 'separation', restart, iteration, vaf: iteration === 0 ? -0.1154 : 0.9 });
  out.push({ stage: 'comparison' }, { stage: 'emotion model' }, { stage: 'synthesis model' });
  return out;
}

test('the fraction rises monotonically from the first stage to the last and stays within 0..1', () => {
  const progress = createAnalysisProgress({ restarts: 3, maxIterations: 100 });
  let last = -1;
  for (const p of messages()) {
    const { fraction } = progress(p);
    assert.ok(fraction >= last, `went back from ${last} to ${fraction} at ${JSON.stringify(p)}`);
    assert.ok(fraction >= 0 && fraction <= 1);
    last = fraction;
  }
  const weightBeforeSynthesis = 1 - stageWeights['synthesis model'];
  assert.ok(Math.abs(last - weightBeforeSynthesis) < 1e-12, `the last stage starts at ${last}`);
});

test('the fit fills its share start by start: halfway through the second of three starts is half of it', () => {
  const progress = createAnalysisProgress({ restarts: 3, maxIterations: 100 });
  progress({ stage: 'dataset' });
  const { fraction } = progress({ stage: 'separation', restart: 1, iteration: 50, vaf: 0.9 });
  assert.ok(Math.abs(fraction - (stageWeights.dataset + stageWeights.separation / 2)) < 1e-12, String(fraction));
});

test('no VAF before the first iteration or when it is not positive; every stage says what it does', () => {
  const progress = createAnalysisProgress();
  assert.doesNotMatch(progress({ stage: 'separation', restart: 0, iteration: 0, vaf: -0.1154 }).text, /VAF|−|-11/);
  assert.doesNotMatch(progress({ stage: 'separation', restart: 0, iteration: 3, vaf: -0.02 }).text, /VAF/);
  assert.match(progress({ stage: 'separation', restart: 0, iteration: 4, vaf: 0.8512 }).text, /start 1 of 3, iteration 4, VAF so far 85\.1%/);
  for (const stage of Object.keys(stageWeights)) assert.match(progress({ stage }).text, /\w{4,}.*…$/);
  const sum = Object.values(stageWeights).reduce((a, w) => a + w, 0);
  assert.ok(Math.abs(sum - 1) < 1e-12, `weights sum to ${sum}`);
});

test('starts side by side on a pool fill the fit\'s share by their iterations, whichever reports, and show the best VAF', () => {
  const progress = createAnalysisProgress({ restarts: 3, maxIterations: 100 });
  progress({ stage: 'dataset' });
  progress({ stage: 'separation' });
  const at = (p) => progress({ stage: 'separation', parallel: true, workers: 2, ...p });
  at({ restart: 0, iteration: 50, vaf: 0.95 });
  const both = at({ restart: 1, iteration: 50, vaf: 0.9 }); // two half starts of three: a third of the fit
  assert.ok(Math.abs(both.fraction - (stageWeights.dataset + stageWeights.separation / 3)) < 1e-12, String(both.fraction));
  assert.match(both.text, /3 starts side by side on 2 workers, 0 done; start 2 at iteration 50, VAF so far 95\.0%/);
  const done = at({ restart: 1, iteration: 100, done: true });
  assert.ok(done.fraction > both.fraction);
  assert.match(done.text, /, 1 done;/);
  // Restart 0 reporting an earlier iteration again does not take the bar back.
  assert.equal(at({ restart: 0, iteration: 10, vaf: 0.5 }).fraction, done.fraction);
});

test('the emotion model\'s folds on the pool fill its share fold by fold, and the join\'s stages do not take the bar back', () => {
  const progress = createAnalysisProgress({ restarts: 3, maxIterations: 100 });
  const before = stageWeights.dataset + stageWeights.separation + stageWeights.comparison;
  const none = progress({ stage: 'emotion model', done: 0, total: 195, workers: 3 });
  assert.ok(Math.abs(none.fraction - before) < 1e-12, String(none.fraction));
  const half = progress({ stage: 'emotion model', done: 98, total: 195, workers: 3 });
  assert.ok(Math.abs(half.fraction - (before + (stageWeights['emotion model'] * 98) / 195)) < 1e-12, String(half.fraction));
  assert.equal(half.text, 'Fitting the emotion model: cross-validation, 98 of 195 folds on 3 workers…');
  // The session worker's analyse then announces its stages from the dataset on: the bar stays.
  assert.equal(progress({ stage: 'dataset' }).fraction, half.fraction);
  assert.ok(progress({ stage: 'synthesis model' }).fraction > half.fraction);
});
