// The whole analysis in wasm (analyse binding): shapes and labels on a demo corpus made in the
// module, the same numbers as the step-by-step bindings, progress stages, cancel, the browser's
// size limit, and the emotion model's designed effects.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { demoOptions } from '../../web/demo-options.js';
import { loadWasm } from '../support/wasm.mjs';

let wasm;
let motions;
let names;
const demo = { actors: 2, takes: 1 };
const quick = { sources: 3, positive: true, restarts: 1, maxIterations: 10, seed: 5 };

before(async () => {
  wasm = await loadWasm();
  const layout = wasm.demoCorpusLayout(demo);
  names = layout.map((t) => t.name);
  motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
});

test('analyse: dataset, separation, PCA, per-sample vectors and the emotion model in one call', () => {
  const stages = [];
  let iterations = 0;
  const r = wasm.analyse(motions, names, quick, (p) => {
    if (p.iteration === undefined) stages.push(p.stage);
    else iterations++;
  });
  assert.deepEqual(stages, ['dataset', 'separation', 'comparison', 'emotion model']);
  assert.ok(iterations >= 10);
  assert.equal(r.cancelled, false);
  assert.equal(r.dataset.X.rows, 100);
  assert.equal(r.dataset.trials.length, 10);
  assert.equal(r.separation.weights.rows, 100);
  assert.ok(r.separation.weights.data.every((w) => w >= 0), 'positive weights');
  assert.equal(r.pca.components, 3);
  assert.ok(r.separation.vaf > r.pca.vaf, `${r.separation.vaf} vs ${r.pca.vaf}`);
  assert.equal(r.vafPerDof.length, 10);
  assert.equal(r.vafPerTrial.length, 10);
  // Per-sample weight vectors are the separation's rows: feature p = dof * sources + source.
  const { weights } = r.emotionTrials;
  assert.equal(weights.rows, 10);
  assert.equal(weights.cols, 30);
  for (let sample = 0; sample < 10; ++sample)
    for (let dof = 0; dof < 10; ++dof)
      for (let j = 0; j < 3; ++j)
        assert.equal(weights.data[sample * 30 + dof * 3 + j], r.separation.weights.data[(sample * 10 + dof) * 3 + j]);
  assert.equal(r.emotionTrials.neutral, 'neutral');
  assert.equal(r.emotionFitted, true, r.emotionReason);
  assert.equal(r.emotion.model.styles.length, 4);
  assert.equal(r.emotion.description.length, 4);
  assert.equal(r.emotion.gram.length, 5 * 10 * 4 * 4);  // per style, augmented (sources + 1) blocks
  assert.equal(r.emotion.delays.styles[0].style, 'neutral');

  // The same X and options through the separate binding give the same fit, bit for bit.
  const direct = wasm.separate(r.dataset.X, quick, null);
  assert.deepEqual(direct.weights.data, r.separation.weights.data);
  assert.equal(direct.vaf, r.separation.vaf);
});

test('analyse with one source finds the demo corpus\'s designed arm-swing effects', () => {
  const r = wasm.analyse(motions, names, { ...quick, sources: 1 }, null);
  const change = (style, dof) => r.emotion.features.find((s) => s.style === style).dofs.find((d) => d.name === dof).changePercent;
  for (const arm of ['shoulder_l.flexion', 'shoulder_r.flexion']) {
    assert.ok(change('sad', arm) < -30, `sad ${arm} ${change('sad', arm)}`);
    assert.ok(change('angry', arm) > 15, `angry ${arm} ${change('angry', arm)}`);
  }
});

test('limits(): the core\'s option ranges, the ones analyse enforces', () => {
  const limits = wasm.limits();
  assert.deepEqual(limits, {
    sources: { min: 1, max: 16 }, sweepSources: 8, samples: { min: 8, max: 10000 },
    synthesis: { cycles: { min: 1, max: 50, default: 4 }, fps: { min: 10, max: 240, default: 60 } },
    demo: { defaults: { seed: 2007, actors: 13, takes: 3, fps: 60 }, actors: { min: 1, max: 99 }, takes: { min: 1, max: 9 }, fps: [60, 120] },
  });
  // The demo's defaults are what generating without options gives, and the page's (web/demo-options.js,
  // also read by the build's precomputed demo analysis); its limits are enforced.
  assert.deepEqual(wasm.demoCorpusLayout(limits.demo.defaults), wasm.demoCorpusLayout({}));
  assert.deepEqual({ ...demoOptions }, limits.demo.defaults);
  assert.throws(() => wasm.demoCorpusLayout({ actors: limits.demo.actors.max + 1 }), /actors must be 1\.\.99, not 100/);
  assert.throws(() => wasm.analyse(motions, names, { ...quick, sources: limits.sources.max + 1 }, null),
    /sources = 17 must be between 1 and 16/);
  assert.throws(() => wasm.analyse(motions, names, { ...quick, samples: limits.samples.min - 1 }, null),
    /samples per cycle must be 8\.\.10000, got 7/);
  assert.equal(wasm.analyse(motions, names, { ...quick, samples: limits.samples.min }, null).dataset.X.cols, 8);
});

test('analyse: cancel from the progress callback, the browser size limit, bad options', () => {
  let calls = 0;
  const cancelled = wasm.analyse(motions, names, quick, (p) => (p.iteration === undefined ? undefined : ++calls < 2));
  assert.equal(cancelled.cancelled, true);
  assert.equal(cancelled.separation.stopReason, 'cancelled');
  assert.equal(cancelled.emotionFitted, undefined);

  assert.equal(wasm.browserMatrixValueLimit, 2_000_000);
  assert.throws(() => wasm.analyse(motions, names, { ...quick, maxMatrixValues: 9_999 }, null),
    /100 rows x 100 samples = 10,000 values; the limit is 9,999 values/);
  assert.throws(() => wasm.analyse(motions, names, { ...quick, selection: 'some' }, null), /selection must be/);
  assert.throws(() => wasm.analyse(motions, names.slice(1), quick, null), /one name per motion/);
  const neutralOnly = names.map((n, i) => [n, i]).filter(([n]) => n.includes('neutral'));
  const r = wasm.analyse(neutralOnly.map(([, i]) => motions[i]), neutralOnly.map(([n]) => n), quick, null);
  assert.equal(r.emotionFitted, false);
  assert.match(r.emotionReason, /only the neutral style/);
});
