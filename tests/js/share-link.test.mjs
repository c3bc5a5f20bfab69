// Share links (web/exports/share-link.js, model-pack.js) under Node with the real wasm module:
// the version 4 link opens the same stimulus (styles, view; poses within 1 cm of a 1.7 m body
// relative to the pelvis for neutral, each style and a blend, each from its own link, which
// carries the sender's foot lock for it; cycle duration within 1%), its size stays under the
// measured characters with margin (tests/js/share-link-measure.mjs prints
// the figures), version 1 and 2 links still open, and a damaged link says so.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { deflateSync, strToU8 } from 'fflate';
import { loadWasm } from '../support/wasm.mjs';
import { makeShareLink, readShareLink } from '../../web/exports/share-link.js';
import { packModel } from '../../web/exports/model-pack.js';
import { packModelV3 } from '../../web/exports/model-pack-v3.js';
import { stimulusDifference, styleVectors } from './share-link-fidelity.mjs';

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
  const styles = synthesizer.styles();
  const vectorOf = (named) => styles.map((s) => named[s] ?? 0);
  const linkOf = (named) => makeShareLink({ model, styles: named, view, lock: synthesizer.lockEffect(vectorOf(named)) }, `${base}#old`);
  const link = linkOf({ angry: 0.5, sad: -0.25 });
  assert.ok(link.startsWith(`${base}#share=`));
  const state = readShareLink(link.slice(base.length));
  assert.deepEqual(state.styles, { angry: 0.5, sad: -0.25 });
  assert.deepEqual(state.view, view);
  // The feet are locked by default: the link carries the lock's effect on its walk, 256 samples of
  // the legs' hip, knee and ankle rotation channels.
  assert.equal(state.lock.rows, 256);
  assert.equal(state.lock.cols, 18);

  const chars = link.length - base.length;
  assert.ok(chars < 12_000, `link ${chars} chars`);  // measured 10.4-11.3 k (8.8 k of it the model)

  const shared = wasm.synthesizerFromJson(state.model);
  assert.deepEqual(shared.styles(), synthesizer.styles());
  assert.deepEqual(Array.from(shared.pointParents()), Array.from(synthesizer.pointParents()));
  // Each vector's own link (neutral, each style, a blend), then this link's vector.
  const named = (e) => Object.fromEntries(styles.map((s, i) => [s, e[i]]));
  const lockOfLink = (e) => readShareLink(linkOf(named(e)).slice(base.length)).lock;
  const vectors = [...styleVectors(styles), { name: 'the link\'s', e: vectorOf(state.styles) }];
  const difference = stimulusDifference(synthesizer, shared, { vectors, lock: lockOfLink });
  assert.ok(difference.poseCm < 1, `poses differ by ${difference.poseCm} cm (${difference.where})`);
  assert.ok(difference.cycleSeconds < 0.01, `cycle duration differs by ${difference.cycleSeconds}`);
  assert.ok(difference.rootPath < 0.025, `root path differs by ${difference.rootPath} of the stride`);
  // Why the lock travels: the receiver's own lock on the packed model plants feet elsewhere
  // (measured 2.1-7.4 cm on this model).
  const reopened = wasm.synthesizerFromJson(state.model);
  const own = stimulusDifference(synthesizer, reopened, { vectors, lock: null });
  assert.ok(own.poseCm > 1, `the receiver's own lock: ${own.poseCm} cm`);
  reopened.delete();
  // The plausibility readout's data range (the recorded cycles' spread) travels with the link.
  const neutral = synthesizer.styles().map(() => 0);
  const [before, after] = [synthesizer, shared].map((s) => JSON.parse(s.reportedCycle(neutral, 40).report).data);
  assert.ok(before.stride[0] < before.stride[1] && before.speed[0] < before.speed[1], JSON.stringify(before));
  for (const key of ['stride', 'speed'])
    before[key].forEach((v, i) => assert.ok(Math.abs(after[key][i] / v - 1) < 1e-3, `${key}: ${after[key]} vs ${before[key]}`));
  // So does the recorded range of motion, to its 0.1 step.
  const [ranges, sharedRanges] = [model, state.model].map((text) => JSON.parse(text).jointRange);
  assert.equal(sharedRanges.length, ranges.length);
  ranges.flat().forEach((v, i) => assert.ok(Math.abs(sharedRanges.flat()[i] - v) <= 0.05 + 1e-9, `jointRange: ${sharedRanges.flat()[i]} vs ${v}`));
  assert.equal(JSON.parse(shared.reportedCycle(neutral, 40).report).rangeOf, 'recordings');
  shared.delete();
});

test('version 1 to 3 links still open; a damaged link says so', () => {
  const state = { v: 1, model, styles: { happy: 1 }, view: { mode: 'mannequin' } };
  const packed = Buffer.from(deflateSync(strToU8(JSON.stringify(state)), { level: 9 })).toString('base64url');
  assert.deepEqual(readShareLink(`#share=${packed}`), state);
  // Version 2: [2][state JSON length, 4 bytes][state JSON][model-pack.js bytes], deflated.
  const head = strToU8(JSON.stringify({ styles: { sad: 1 }, view: {} }));
  const v2 = packModel(model);
  const bytes = new Uint8Array(5 + head.length + v2.length);
  bytes[0] = 2;
  new DataView(bytes.buffer).setUint32(1, head.length);
  bytes.set(head, 5);
  bytes.set(v2, 5 + head.length);
  const opened = readShareLink(`#share=${Buffer.from(deflateSync(bytes, { level: 9 })).toString('base64url')}`);
  assert.deepEqual(opened.styles, { sad: 1 });
  const reopened = wasm.synthesizerFromJson(opened.model);
  assert.ok(stimulusDifference(synthesizer, reopened).poseCm < 1);
  reopened.delete();
  // Version 3: the same layout with model-pack-v3.js bytes and no lock.
  const v3 = packModelV3(model);
  const bytes3 = new Uint8Array(5 + head.length + v3.length);
  bytes3.set(bytes.subarray(0, 5 + head.length));
  bytes3[0] = 3;
  bytes3.set(v3, 5 + head.length);
  const opened3 = readShareLink(`#share=${Buffer.from(deflateSync(bytes3, { level: 9 })).toString('base64url')}`);
  assert.deepEqual(opened3.styles, { sad: 1 });
  assert.equal(opened3.lock, undefined);
  assert.ok(JSON.parse(opened3.model).perStyle.length > 1);
  const link = makeShareLink({ model, styles: {}, view: {} }, base);
  assert.throws(() => readShareLink(link.slice(base.length, -200)), /damaged/);
  assert.equal(readShareLink('#other'), null);
});

// Found by tests/fuzz/fuzz_share_link.mjs: a packed row claiming 2^30 values made the decoder
// allocate them (the tab ran out of memory); a version-1 link of broken JSON threw a bare SyntaxError.
test('crafted links are refused as damaged without allocating what they claim', async () => {
  const { IntReader, maxTableValues } = await import('../../web/exports/varint.js');
  const varint = (v) => {
    const out = [];
    for (let z = 2 * v; ; z = Math.floor(z / 128)) {
      if (z < 128) return [...out, z];
      out.push((z % 128) | 128);
    }
  };
  const started = performance.now();
  assert.throws(() => new IntReader(Uint8Array.from([...varint(2 ** 30), 0])).series(1), /damaged table/);
  assert.throws(() => new IntReader(Uint8Array.from([...varint(maxTableValues + 1), 0])).series(1), /damaged table/);
  assert.throws(() => new IntReader(Uint8Array.from([...varint(1e9), 1, 2])).values(1), /damaged table/);
  assert.ok(performance.now() - started < 1000);
  assert.deepEqual(new IntReader(Uint8Array.from([...varint(3), ...varint(2), ...varint(1), ...varint(2)])).series(1), [1, 2, 0]);
  const v1 = (text) => `#share=${Buffer.from(deflateSync(strToU8(text))).toString('base64url')}`;
  assert.throws(() => readShareLink(v1('{"v": 1, "model": ')), /^Error: the share link is damaged/);
  assert.throws(() => readShareLink(v1('{"v": 1, "styles": {}}')), /the share link is damaged \(it holds no model\)/);
  assert.equal(readShareLink(v1('{"v": 1, "model": "{}"}')).model, '{}');
});
