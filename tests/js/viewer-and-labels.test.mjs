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

test('edited joint roles make an unmappable skeleton usable (the app\'s role editor)', () => {
  const { name, text } = wasm.generateDemoFile(demo, 0);
  // Names no preset knows, for both arms.
  const renamed = text.replace(/\bLeftArm\b/g, 'Bone17').replace(/\bLeftForeArm\b/g, 'Bone18').replace(/\bRightArm\b/g, 'Bone21').replace(/\bRightForeArm\b/g, 'Bone22');
  const motion = wasm.readBvh(renamed, name);
  try {
    const found = wasm.jointRoles(motion);
    const unmapped = ['shoulder_l', 'elbow_l', 'shoulder_r', 'elbow_r'].filter((r) => found.missing.includes(r));
    if (unmapped.length) {
      const before = wasm.buildDataset([motion], [name], { dofs: 'paper' });
      assert.equal(before.trials[0].usable, false);
      assert.match(before.trials[0].reason, /shoulder|elbow/);
    }
    const roles = [{ clavicle_l: 'LeftShoulder', shoulder_l: 'Bone17', elbow_l: 'Bone18', clavicle_r: 'RightShoulder', shoulder_r: 'Bone21', elbow_r: 'Bone22' }];
    const after = wasm.buildDataset([motion], [name], { dofs: 'paper', roles });
    assert.equal(after.trials[0].usable, true, after.trials[0].reason);
    assert.throws(() => wasm.buildDataset([motion], [name], { roles: [{ elbow_l: 'NoSuchJoint' }] }), /no joint of that name/);
  } finally {
    motion.delete();
  }
});
