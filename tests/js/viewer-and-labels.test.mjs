// What the app's worker calls besides parsing: demo files, viewer positions, labels, a dataset with edited labels.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { loadWasm } from '../support/wasm.mjs';
import { walkingFigureBvh } from '../support/make-bvh.mjs';

const wasm = await loadWasm();
const demo = { actors: 2, takes: 1 };

test('labelFromFileName reads actor, style and take', () => {
  assert.deepEqual(wasm.labelFromFileName('a03_angry_2.bvh', ''), { actor: 'a03', style: 'angry', take: '2', matched: true });
  assert.deepEqual(wasm.labelFromFileName('dataset-1_walk_sad_001.bvh', ''), { actor: '', style: 'sad', take: '001', matched: true });
  const custom = wasm.labelFromFileName('walk-sad-03.bvh', '{actor}-{style}-{take}');
  assert.deepEqual(custom, { actor: 'walk', style: 'sad', take: '03', matched: true });
});

test('viewerPositions adds end sites after the joints and agrees with jointAndEndSitePositions when offsets add', () => {
  const motion = wasm.readBvh(walkingFigureBvh({ frames: 12 }), 'walk.bvh');
  try {
    const { positions, positionsReplaceOffsets } = wasm.viewerPositions(motion, {});
    assert.equal(positionsReplaceOffsets, false);
    const reference = motion.jointAndEndSitePositions();
    assert.equal(positions.length, reference.length);
    for (let i = 0; i < positions.length; ++i) assert.ok(Math.abs(positions[i] - reference[i]) < 1e-9);
    assert.throws(() => wasm.viewerPositions(motion, { positionChannels: 'sideways' }), /positionChannels must be/);
  } finally {
    motion.delete();
  }
});

test('buildDataset on demo walks honours edited labels', () => {
  const layout = wasm.demoCorpusLayout(demo);
  assert.equal(layout.length, 2 * 5);
  const picked = [0, 2, 5].map((i) => wasm.generateDemoFile(demo, i));
  const motions = picked.map(({ name, text }) => wasm.readBvh(text, name));
  try {
    const names = picked.map((f) => f.name);
    const labels = [null, { actor: 'x', style: 'proud', take: '9' }, null];
    const d = wasm.buildDataset(motions, names, { dofs: 'paper', labels });
    assert.equal(d.trials.length, 3);
    assert.ok(d.trials.every((t) => t.usable), JSON.stringify(d.trials.map((t) => t.reason)));
    assert.equal(d.trials[0].label.style, layout[0].style);
    assert.deepEqual(d.trials[1].label, { actor: 'x', style: 'proud', take: '9' });
    assert.equal(d.X.rows, 3 * 10);
  } finally {
    for (const m of motions) m.delete();
  }
});
