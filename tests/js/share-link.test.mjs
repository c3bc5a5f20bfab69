// Share links (web/exports/share-link.js, model-pack.js) under Node with the real wasm module:
// the packed link opens the same stimulus (styles, view, poses within 0.25% of body height
// relative to the pelvis, cycle duration), is a small fraction of the deflated JSON, version 1
// links still open, and a damaged link says so.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { deflateSync, strToU8 } from 'fflate';
import { loadWasm } from '../support/wasm.mjs';
import { makeShareLink, readShareLink } from '../../web/exports/share-link.js';

let wasm;
let synthesizer;
let model;
const base = 'http://127.0.0.1:5173/';

before(async () => {
  wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  const layout = wasm.demoCorpusLayout(demo);
  const motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
  synthesizer = wasm.buildSynthesizer(motions, layout.map((t) => t.name), { sources: 3, positive: true, restarts: 1, maxIterations: 15, seed: 5 });
  model = synthesizer.toJson();
  for (const m of motions) m.delete();
});

test('a packed share link opens the same stimulus and is a few per cent of the deflated model', () => {
  const view = { mode: 'points', view: '45', inPlace: false, speed: 1.5, dotSize: 2, lines: true, pointJoints: ['Head', 'LeftHand'] };
  const link = makeShareLink({ model, styles: { angry: 0.5, sad: -0.25 }, view }, `${base}#old`);
  assert.ok(link.startsWith(`${base}#share=`));
  const state = readShareLink(link.slice(base.length));
  assert.deepEqual(state.styles, { angry: 0.5, sad: -0.25 });
  assert.deepEqual(state.view, view);

  const deflatedJson = Math.ceil((deflateSync(strToU8(model), { level: 9 }).length * 4) / 3);
  const chars = link.length - base.length;
  assert.ok(chars < 0.1 * deflatedJson, `link ${chars} chars, deflated JSON ${deflatedJson}`);

  const shared = wasm.synthesizerFromJson(state.model);
  assert.deepEqual(shared.styles(), synthesizer.styles());
  assert.deepEqual(Array.from(shared.pointParents()), Array.from(synthesizer.pointParents()));
  const points = synthesizer.pointCount();
  const styles = synthesizer.styles();
  for (let k = -1; k < styles.length; ++k) {
    const e = styles.map((_, i) => (i === k ? 1 : 0));
    const a = synthesizer.pointPositions(e, 30), b = shared.pointPositions(e, 30);
    let worst = 0, low = Infinity, high = -Infinity;
    for (let f = 0; f < 30; ++f)
      for (let p = 0; p < points; ++p)
        for (let c = 0; c < 3; ++c) {
          const i = (f * points + p) * 3 + c, pelvis = f * points * 3 + c;
          worst = Math.max(worst, Math.abs(a[i] - a[pelvis] - (b[i] - b[pelvis])));
          if (c === 1) [low, high] = [Math.min(low, a[i]), Math.max(high, a[i])];
        }
    assert.ok(worst < 0.0025 * (high - low), `${styles[k] ?? 'neutral'}: poses differ by ${worst} (body ${high - low})`);
    assert.ok(Math.abs(shared.cycleSeconds(e) - synthesizer.cycleSeconds(e)) < 1e-4);
  }
  shared.delete();
});

test('version 1 links still open; a damaged link says so', () => {
  const state = { v: 1, model, styles: { happy: 1 }, view: { mode: 'mannequin' } };
  const packed = Buffer.from(deflateSync(strToU8(JSON.stringify(state)), { level: 9 })).toString('base64url');
  assert.deepEqual(readShareLink(`#share=${packed}`), state);
  const link = makeShareLink({ model, styles: {}, view: {} }, base);
  assert.throws(() => readShareLink(link.slice(base.length, -200)), /damaged/);
  assert.equal(readShareLink('#other'), null);
});
