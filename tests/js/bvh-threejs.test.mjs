// Forward kinematics of our wasm parser agree with three.js BVHLoader + Bone world matrices
// on the real Bandai walks (and edge files three.js can read). The stock loader stores its
// keyframes as float32, which alone moves positions by ~1e-7 of the figure's size; so:
//  - stock loader: |ours - three| <= 1e-6 x the figure's extent in that frame;
//  - loader with float64 keyframes (same code, no float32 rounding): <= 1e-9 x |position|,
//    which shows the conventions (rotation order, offsets, hierarchy) are identical.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { KeyframeTrack, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { loadWasm, sharedData } from '../support/wasm.mjs';

const wasm = await loadWasm();
const bandai = join(sharedData, 'bandai-d1-walk');
const edge = join(sharedData, 'bvh-edge');
const skip = existsSync(bandai) ? false : `shared data absent at ${sharedData}`;

// World positions of every named joint, every frame, as three.js computes them: the clip's
// keyframe i sets each bone's position and quaternion, then the skeleton's world matrices.
function threeWorldPositions(text, float64) {
  const stock = KeyframeTrack.prototype.ValueBufferType;
  if (float64) KeyframeTrack.prototype.ValueBufferType = Float64Array;
  let parsed;
  try {
    parsed = new BVHLoader().parse(text);
  } finally {
    KeyframeTrack.prototype.ValueBufferType = stock;
  }
  const { skeleton, clip } = parsed;
  const bones = new Map(skeleton.bones.map((b) => [b.name, b]));
  const tracks = clip.tracks.map((t) => {
    const [name, property] = t.name.split('.');
    return { bone: bones.get(name), property, values: t.values };
  });
  const frames = clip.tracks[0].times.length;
  const root = skeleton.bones[0];
  const out = [];
  const p = new Vector3();
  for (let f = 0; f < frames; ++f) {
    for (const { bone, property, values } of tracks) {
      if (property === 'position') bone.position.fromArray(values, f * 3);
      else bone.quaternion.fromArray(values, f * 4);
    }
    root.updateMatrixWorld(true);
    const frame = new Map();
    for (const [name, bone] of bones) if (name !== 'ENDSITE') frame.set(name, bone.getWorldPosition(p).toArray());
    out.push(frame);
  }
  return out;
}

// Largest relative difference over all joints and frames: per joint (|three| or 1), or per
// frame (the largest |three| in it, the figure's extent).
function compare(text, fileName, { float64 = false, perFrame = false } = {}) {
  const { motion, diagnostics } = wasm.parseBvh(text, fileName);
  assert.ok(motion, diagnostics.map((d) => d.text).join('\n'));
  try {
    const names = motion.jointNames();
    const ours = motion.jointPositions();
    const theirs = threeWorldPositions(text, float64);
    assert.equal(theirs.length, motion.frameCount);
    let worst = 0;
    for (let f = 0; f < motion.frameCount; ++f) {
      const extent = Math.max(1, ...[...theirs[f].values()].map((t) => Math.hypot(...t)));
      names.forEach((name, j) => {
        const t = theirs[f].get(name);
        assert.ok(t, `three.js has no bone ${name}`);
        const o = ours.subarray((f * names.length + j) * 3, (f * names.length + j) * 3 + 3);
        const scale = perFrame ? extent : Math.max(Math.hypot(...t), 1);
        worst = Math.max(worst, Math.hypot(o[0] - t[0], o[1] - t[1], o[2] - t[2]) / scale);
      });
    }
    return worst;
  } finally {
    motion.delete();
  }
}

const walks = skip ? [] : readdirSync(bandai).filter((f) => f.endsWith('.bvh')).sort();

test('world positions agree with stock three.js on every Bandai walk to 1e-6 of the figure size', { skip }, (t) => {
  assert.equal(walks.length, 30);
  let worst = 0;
  for (const file of walks) {
    const error = compare(readFileSync(join(bandai, file), 'utf8'), file, { perFrame: true });
    assert.ok(error <= 1e-6, `${file}: relative error ${error}`);
    worst = Math.max(worst, error);
  }
  t.diagnostic(`worst relative difference ${worst.toExponential(2)}`);
});

test('world positions agree with float64-keyframe three.js on every Bandai walk to 1e-9 per joint', { skip }, (t) => {
  let worst = 0;
  for (const file of walks) {
    const error = compare(readFileSync(join(bandai, file), 'utf8'), file, { float64: true });
    assert.ok(error <= 1e-9, `${file}: relative error ${error}`);
    worst = Math.max(worst, error);
  }
  t.diagnostic(`worst relative difference ${worst.toExponential(2)}`);
});

test('world positions agree with three.js on edge files with other rotation orders and channel sets', { skip }, () => {
  for (const file of [
    'real/mixed_rot_orders_XYZ_YXZ__animated_drawings_fair1_zombie.bvh',
    'real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh',
    'real/6ch_all_joints__24fps__walk-cycle_creativeinquiry.bvh',
    'derived/derived_3ch_root_sciE__threejs_pirouette_4bd7c4d_first3frames.bvh',
  ]) {
    const text = readFileSync(join(edge, file), 'utf8');
    const error = compare(text, file, { float64: true });
    assert.ok(error <= 1e-9, `${file}: relative error ${error}`);
    assert.ok(compare(text, file, { perFrame: true }) <= 1e-6, file);
  }
});
