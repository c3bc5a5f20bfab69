// Whole-body synthesis in wasm: a Synthesizer built from a small demo corpus, one cycle of
// points for the viewer, BVH that our parser and three.js BVHLoader read, CSV, model JSON round
// trip with identical points, a newer model version refused, bad style values refused; the mean
// skeleton and the data's stride as options.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { loadWasm } from '../support/wasm.mjs';

let wasm;
let motions;
let synth;
const demo = { actors: 2, takes: 1 };

before(async () => {
  wasm = await loadWasm();
  const layout = wasm.demoCorpusLayout(demo);
  motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
  synth = wasm.buildSynthesizer(motions, layout.map((t) => t.name),
    { sources: 2, positive: true, restarts: 1, maxIterations: 10, seed: 5 });
});

after(() => {
  synth.delete();
  for (const m of motions) m.delete();
});

test('styles and one cycle of points for the viewer', () => {
  assert.deepEqual(synth.styles(), ['happy', 'angry', 'sad', 'fearful']);
  assert.equal(synth.neutral(), 'neutral');
  assert.equal(synth.pointCount(), 26);
  assert.equal(synth.pointNames().length, 26);
  assert.equal(synth.pointParents()[0], -1);
  const e = [0, 1, 0, 0];
  const points = synth.pointPositions(e, 30);
  assert.ok(points instanceof Float64Array);
  assert.equal(points.length, 30 * 26 * 3);
  assert.ok(points.every(Number.isFinite));
  // The root walks one stride (along +Z in the demo) over the cycle.
  const stride = synth.stride(e);
  assert.ok(stride[2] > 50, `stride ${stride[2]}`);
  const seconds = synth.cycleSeconds(e);
  assert.ok(seconds > 0.5 && seconds < 2, `${seconds} s`);
  assert.notEqual(synth.cycleSeconds([0, 0, 1, 0]), seconds);
});

test('BVH export parses with our parser and three.js; CSV has a row per frame', () => {
  const e = [0.5, 0, 1.5, -0.5];
  const bvh = synth.toBvh(e, 3, 60);
  const { motion, diagnostics } = wasm.parseBvh(bvh, 'walk.bvh');
  assert.deepEqual(diagnostics, []);
  const frames = Math.floor(3 * synth.cycleSeconds(e) * 60 + 1e-9) + 1;
  assert.equal(motion.frameCount, frames);
  assert.equal(motion.jointCount(), 21);
  motion.delete();
  const { skeleton, clip } = new BVHLoader().parse(bvh);
  assert.equal(skeleton.bones.length, 26);
  assert.ok(Math.abs(clip.duration - (frames - 1) / 60) < 1e-6);
  const csv = synth.pointsCsv(e, 1, 30).trim().split('\n');
  assert.ok(csv[0].startsWith('frame,time,Hips_x') || csv[0].startsWith('frame,time,'));
  assert.equal(csv[0].split(',').length, 2 + 26 * 3);
  assert.equal(csv.length, 1 + Math.floor(synth.cycleSeconds(e) * 30 + 1e-9) + 1);
});

test('model JSON round trip gives identical points; newer versions are refused', () => {
  const json = synth.toJson();
  assert.equal(JSON.parse(json).format, 'anechoic-lab-model');
  const loaded = wasm.synthesizerFromJson(json);
  const e = [0.2, -1, 2, 0];
  assert.deepEqual(loaded.pointPositions(e, 12), synth.pointPositions(e, 12));
  assert.equal(loaded.toJson(), json);
  loaded.delete();
  const newer = JSON.stringify({ ...JSON.parse(json), version: 2 });
  assert.throws(() => wasm.synthesizerFromJson(newer), /version 2 is newer/);
  assert.throws(() => wasm.synthesizerFromJson('{"format": "other"}'), /not an Anechoic Lab model/);
});

test('bad style values and frame counts are refused with a message', () => {
  assert.throws(() => synth.pointPositions([1, 0], 30), /2 style values given, the model has 4/);
  assert.throws(() => synth.pointPositions([0, 0, 0, 0], 0), /frames per cycle/);
  assert.throws(() => synth.toBvh([0, 0, 0, 0], 0, 60), /cycles must be 1\.\.50, not 0/);
  assert.throws(() => synth.pointsCsv([0, 0, 0, 0], 4, 241), /fps must be 10\.\.240, not 241/);
});

test('mean skeleton: offsets averaged over the trials; keepDataStride walks the data stride', () => {
  const names = wasm.demoCorpusLayout(demo).map((t) => t.name);
  const options = { sources: 2, positive: true, restarts: 1, maxIterations: 10, seed: 5 };
  const mean = wasm.buildSynthesizer(motions, names, { ...options, meanSkeleton: true, keepDataStride: true });
  const doc = JSON.parse(mean.toJson());
  assert.equal(doc.skeleton.skeletonTrials, motions.length);
  assert.equal(doc.ground.keepDataStride, true);
  assert.equal(JSON.parse(synth.toJson()).skeleton.skeletonTrials, 0);
  const offsets = motions.map((m) => m.jointOffsets());
  doc.skeleton.joints.forEach((joint, j) => {
    for (let a = 0; a < 3; a++) {
      const average = offsets.reduce((sum, o) => sum + o[3 * j + a], 0) / offsets.length;
      assert.ok(Math.abs(joint.offset[a] - average) < 1e-9, `${joint.name}[${a}]: ${joint.offset[a]} vs ${average}`);
    }
  });
  // The exported walk is on the mean skeleton and parses; a cycle travels the data's stride,
  // which the leg-following default does not in general.
  const { motion, diagnostics } = wasm.parseBvh(mean.toBvh([0, 1, 0, 0], 2, 60), 'mean.bvh');
  assert.deepEqual(diagnostics, []);
  const written = motion.jointOffsets();
  doc.skeleton.joints.forEach((joint, j) => assert.ok(Math.abs(written[3 * j + 1] - joint.offset[1]) < 1e-6));
  motion.delete();
  const legs = wasm.buildSynthesizer(motions, names, { ...options, meanSkeleton: true });
  assert.equal(JSON.parse(legs.toJson()).ground.keepDataStride, false);
  assert.ok(mean.stride([0, 1, 0, 0])[2] > 50);
  assert.notEqual(legs.stride([0, 1, 0, 0])[2], mean.stride([0, 1, 0, 0])[2]);
  legs.delete();
  mean.delete();
});

test('motion(values, cycles, fps): the frames the BVH export writes, with the viewer\'s points at the same phases', () => {
  const e = [0, 1.5, 0, 0];
  const seconds = synth.cycleSeconds(e);
  const motion = synth.motion(e, 2, 60);
  try {
    assert.equal(motion.frameTime, 1 / 60);
    assert.equal(motion.frameCount, Math.floor(2 * seconds * 60 + 1e-9) + 1);
    const { positions } = wasm.viewerPositions(motion, {});
    assert.equal(positions.length, motion.frameCount * synth.pointCount() * 3);
    // Frame 0 is phase 0, the viewer's first frame; the frame one cycle later is the same pose one stride on.
    const cycle = synth.pointPositions(e, 90);
    const points = synth.pointCount();
    for (let i = 0; i < points * 3; ++i) assert.ok(Math.abs(positions[i] - cycle[i]) < 1e-6, `point ${Math.floor(i / 3)}: ${positions[i]} vs ${cycle[i]}`);
    const stride = synth.stride(e);
    const later = Math.round(seconds * 60); // within half a frame of one cycle: compare the pelvis height only roughly
    assert.ok(Math.abs(positions[later * points * 3 + 1] - cycle[1]) < 2, 'pelvis height one cycle on');
    assert.ok(Math.abs(positions[later * points * 3 + 2] - cycle[2] - stride[2]) < 0.05 * Math.abs(stride[2]) + 2, 'one stride on');
  } finally {
    motion.delete();
  }
  assert.throws(() => synth.motion(e, 0, 60), /cycles must be 1\.\.50, not 0/);
});
