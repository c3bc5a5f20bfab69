// The viewer's idea of a figure's up axis and height (web/viewer/body-frame.js): the same walk
// in centimetres, metres, inches, CMU's 5.66 cm units and Z-up gives the same figure rotated
// into Y-up and scaled; every recording in ../shared/data stands up with a human height.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { loadWasm, sharedData } from '../support/wasm.mjs';
import { convertBvh, walkingFigureBvh } from '../support/make-bvh.mjs';
import { bodyFrame, toYUp } from '../../web/viewer/body-frame.js';

const wasm = await loadWasm();

// What the page's worker hands the viewer: joints then end sites, global positions.
function viewerFigure(text, name = 'walk.bvh') {
  const { motion, diagnostics } = wasm.parseBvh(text, name);
  if (!motion) throw new Error(`${name}: ${diagnostics.map((d) => d.message).join('; ')}`);
  const { positions } = wasm.viewerPositions(motion, {});
  const names = motion.jointNames();
  const sites = Array.from(motion.endSiteParents());
  const skeleton = { jointNames: [...names, ...sites.map((p) => `${names[p]} end`)], parents: [...motion.jointParents(), ...sites] };
  const figure = { skeleton, motion: { positions, frameCount: motion.frameCount } };
  motion.delete();
  return figure;
}

const variants = [
  ['centimetres', { scale: 1 }, { axis: 1, sign: 1 }],
  ['metres', { scale: 0.01 }, { axis: 1, sign: 1 }],
  ['inches', { scale: 1 / 2.54 }, { axis: 1, sign: 1 }],
  ['metres, Z up', { scale: 0.01, zUp: true }, { axis: 2, sign: 1 }],
  ["CMU's 5.66 cm units, Z up", { scale: 1 / 5.66, zUp: true }, { axis: 2, sign: 1 }],
];

test('one walk in every unit and up axis: the same figure, scaled, stood up in Y', () => {
  const { name, text } = wasm.generateDemoFile({ actors: 1, takes: 1 }, 0);
  const reference = viewerFigure(text, name);
  const referenceFrame = bodyFrame(reference.skeleton, reference.motion);
  assert.deepEqual(referenceFrame.up, { axis: 1, sign: 1 });
  assert.ok(referenceFrame.height > 140 && referenceFrame.height < 200, `demo walker ${referenceFrame.height} cm`);
  for (const [label, options, up] of variants) {
    const { skeleton, motion } = viewerFigure(convertBvh(text, options), name);
    const frame = bodyFrame(skeleton, motion);
    assert.deepEqual(frame.up, up, label);
    assert.ok(Math.abs(frame.height / options.scale - referenceFrame.height) < 1e-6 * referenceFrame.height, `${label}: height ${frame.height}`);
    const upright = toYUp(motion.positions, frame.up);
    let worst = 0;
    for (let i = 0; i < upright.length; ++i) worst = Math.max(worst, Math.abs(upright[i] / options.scale - reference.motion.positions[i]));
    assert.ok(worst < 1e-4, `${label}: ${worst} cm from the centimetre figure`);
  }
});

test('a figure without foot names stands up along its longest axis', () => {
  for (const zUp of [false, true]) {
    const { skeleton, motion } = viewerFigure(convertBvh(walkingFigureBvh(), { scale: 0.0254, zUp }));
    const frame = bodyFrame(skeleton, motion);
    assert.deepEqual(frame.up, { axis: zUp ? 2 : 1, sign: 1 });
    // Head end site (95 + 10 + 45 + 20 units up) to the feet (95 - 5 - 90), bobbing by 2.
    assert.ok(Math.abs(frame.height / 0.0254 - 170) < 3, `height ${frame.height / 0.0254}`);
  }
});

test('upside down and X-up files are turned the right way (a rotation, never a mirror)', () => {
  const { name, text } = wasm.generateDemoFile({ actors: 1, takes: 1 }, 0);
  const { skeleton, motion } = viewerFigure(text, name);
  const turns = [
    [{ axis: 1, sign: -1 }, ([x, y, z]) => [x, -y, -z]],
    [{ axis: 0, sign: 1 }, ([x, y, z]) => [y, -x, z]],
    [{ axis: 0, sign: -1 }, ([x, y, z]) => [-y, x, z]],
    [{ axis: 2, sign: -1 }, ([x, y, z]) => [x, z, -y]],
  ];
  for (const [up, turn] of turns) {
    const turned = new Float64Array(motion.positions.length);
    for (let i = 0; i < turned.length; i += 3) turned.set(turn(motion.positions.subarray(i, i + 3)), i);
    const frame = bodyFrame(skeleton, { positions: turned, frameCount: motion.frameCount });
    assert.deepEqual(frame.up, up);
    const back = toYUp(turned, frame.up);
    for (let i = 0; i < back.length; ++i) assert.ok(Math.abs(back[i] - motion.positions[i]) < 1e-9, `${JSON.stringify(up)} at ${i}`);
  }
});

const shared = (() => {
  if (!existsSync(sharedData)) return [];
  const files = [];
  const walk = (dir) => {
    for (const entry of readdirSync(dir, { withFileTypes: true })) {
      const path = join(dir, entry.name);
      if (entry.isDirectory()) walk(path);
      else if (/\.bvh$/i.test(entry.name)) files.push(path);
    }
  };
  walk(sharedData);
  return files;
})();

test('every walking figure in ../shared/data: its up axis, and a human height in metres', { skip: shared.length ? false : `../shared/data is absent (${sharedData})` }, () => {
  // Animated Drawings' rigs are Z-up; every other recording is Y-up.
  const zUp = /animated_drawings/;
  let checked = 0;
  for (const path of shared) {
    const { motion } = wasm.parseBvh(readFileSync(path, 'utf8'), path);
    if (!motion || motion.frameCount < 1) continue; // the broken files: their errors are tested elsewhere
    let gait = null;
    try {
      gait = wasm.analyseGait(motion, {});
    } catch {
      // no legs found (2-joint and 3-joint samples): no height to compare with
    }
    motion.delete();
    if (!gait) continue;
    const { skeleton, motion: positions } = viewerFigure(readFileSync(path, 'utf8'), path);
    const frame = bodyFrame(skeleton, positions);
    assert.deepEqual(frame.up, { axis: zUp.test(path) ? 2 : 1, sign: 1 }, path);
    const metres = frame.height * gait.unitScale;
    assert.ok(metres > 1.2 && metres < 2.0, `${path}: ${metres.toFixed(2)} m tall`);
    checked++;
  }
  assert.ok(checked >= 40, `${checked} figures checked`);
});
