// Joint roles, joint angles, gait cycles and the dataset X through the wasm bindings.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { loadWasm, sharedData } from '../support/wasm.mjs';
import { walkingFigureBvh } from '../support/make-bvh.mjs';
import { measureWalk } from '../support/walk-measure.mjs';

const wasm = await loadWasm();
const bandai = join(sharedData, 'bandai-d1-walk');

test('jointRoles maps names and lists what is missing', () => {
  const motion = wasm.readBvh(walkingFigureBvh({ frames: 30 }), 'figure.bvh');
  try {
    const { roles, missing, message } = wasm.jointRoles(motion);
    assert.equal(roles.hip_l.joint, 'LeftUpLeg');
    assert.equal(roles.knee_r.joint, 'RightLeg');
    assert.equal(roles.pelvis.joint, 'Hips');
    assert.equal(roles.hip_l.source, 'name');
    assert.equal(roles.ankle_l.joint, null); // the figure's legs end at the knee
    assert.ok(missing.includes('ankle_l') && missing.includes('ankle_r'));
    assert.match(message, /ankle_l, ankle_r/);
    // Gait needs ankles: a JS Error that names them.
    assert.throws(() => wasm.analyseGait(motion, {}), /ankle_l/);
    assert.throws(() => wasm.analyseGait(motion, { roles: { ankle_l: 'NoSuchJoint' } }), /no joint of that name/);
    assert.throws(() => wasm.analyseGait(motion, { roles: { kneecap: 'LeftLeg' } }), /unknown role "kneecap"/);
  } finally {
    motion.delete();
  }
});

test('CMU walk: angles, cycles, cadence and speed', { skip: !existsSync(bandai) && 'shared data absent' }, () => {
  const path = join(sharedData, 'bvh-edge/real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh');
  const motion = wasm.readBvh(readFileSync(path, 'utf8'), path);
  try {
    const angles = wasm.jointAngles(motion, {});
    assert.equal(angles.columns.length, 39);
    assert.equal(angles.columns[angles.columns.indexOf('knee_l.flexion')], 'knee_l.flexion');
    assert.equal(angles.degrees.rows, motion.frameCount);
    assert.deepEqual(angles.up, [0, 1, 0]);
    const gait = wasm.analyseGait(motion, {});
    assert.equal(gait.usable, true, gait.reason);
    assert.equal(gait.method, 'foot contacts');
    assert.ok(gait.keptCycles >= 2);
    assert.ok(gait.cycleDuration > 0.9 && gait.cycleDuration < 1.3, `${gait.cycleDuration}`);
    assert.ok(gait.speed > 0.8 && gait.speed < 1.6, `${gait.speed}`);
    // walk-measure.mjs (three.js) reads the figure's units as the core does (not as centimetres:
    // it stands about 30 units tall).
    const measured = measureWalk(readFileSync(path, 'utf8'));
    assert.ok(Math.abs(measured.metresPerUnit / gait.unitScale - 1) < 1e-5, `${measured.metresPerUnit} vs ${gait.unitScale}`);
    const doubled = wasm.analyseGait(motion, { unitScale: 2 * gait.unitScale });
    assert.ok(Math.abs(doubled.speed - 2 * gait.speed) < 1e-9);
    assert.equal(doubled.unitScaleInferred, false);
  } finally {
    motion.delete();
  }
});

test('all Bandai walks into X', { skip: !existsSync(bandai) && 'shared data absent' }, () => {
  const names = readdirSync(bandai).filter((f) => f.endsWith('.bvh')).sort();
  const motions = names.map((n) => wasm.readBvh(readFileSync(join(bandai, n), 'utf8'), n));
  try {
    const d = wasm.buildDataset(motions, names, { dofs: 'paper', selection: 'middle' });
    assert.equal(d.trials.length, 30);
    assert.equal(d.dofs.length, 10);
    assert.equal(d.X.rows, 29 * 10);
    assert.equal(d.X.cols, 100);
    assert.equal(d.X.data.length, 290 * 100);
    assert.equal(d.rowMeans.length, 290);
    assert.equal(d.neutralStyle, 'normal');
    const bad = d.trials.find((t) => t.name === 'dataset-1_walk_normal_002.bvh');
    assert.equal(bad.usable, false);
    assert.match(bad.reason, /no full gait cycle/);
    assert.equal(bad.sampleCount, 0);
    const angry = d.trials.find((t) => t.name === 'dataset-1_walk_angry_001.bvh');
    assert.deepEqual(angry.label, { actor: '', style: 'angry', take: '001' });
    assert.ok(angry.gait.keptCycles >= 3);
    // Row labels: sample-major, dof fastest.
    const r = angry.firstSample * 10 + 3;
    assert.equal(d.rows.trial[r], d.trials.indexOf(angry));
    assert.equal(d.rows.dof[r], 3);
    assert.equal(d.dofs[3], 'knee_r.flexion');
    let sum = 0;
    for (let t = 0; t < 100; ++t) sum += d.X.data[r * 100 + t];
    assert.ok(Math.abs(sum / 100 - d.rowMeans[r]) < 1e-9);
    assert.throws(() => wasm.buildDataset(motions, names, { dofs: 'knee_l.bend' }), /unknown degree of freedom/);
    assert.throws(() => wasm.buildDataset(motions, names, { selection: 'best' }), /selection must be/);
  } finally {
    for (const m of motions) m.delete();
  }
});
