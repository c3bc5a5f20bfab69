// The pieces behind "instant on return and for the demo" (#18 item 5): the JSON the shipped demo
// analysis travels in keeps every value exactly (typed arrays, NaN, -0), and the analysis key
// changes with everything that changes the result and nothing else.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { toTypedJson, fromTypedJson } from '../../web/typed-json.js';
import { analysisKey } from '../../web/analysis-key.js';
import { analyseMotions } from '../../web/analysis-summary.js';
import { loadWasm } from '../support/wasm.mjs';

test('typed JSON round-trips typed arrays, NaN, ±Infinity and -0 bit for bit', () => {
  const value = { a: Float64Array.of(0.1, -0, NaN, Infinity, -Infinity, 1e-300), b: Int32Array.of(-3, 7), c: [NaN, -0, 2 / 3], d: { e: 'x', f: null } };
  const back = fromTypedJson(toTypedJson(value));
  assert.ok(back.a instanceof Float64Array && back.b instanceof Int32Array);
  assert.deepEqual(back, value); // deepEqual tells -0 from 0 and NaN equals NaN
  assert.ok(Object.is(back.a[1], -0) && Object.is(back.c[1], -0));
});

test('the analysis key follows the core, the fit settings and each file, not the method shown', async () => {
  const settings = { dofs: 'paper', samples: 100, selection: 'middle', sources: 3, positive: true, method: 'anechoic', useLoopingClips: false };
  const files = [{ name: 'a.bvh', actor: '01', style: 'angry', take: '1', roleEdits: null, content: 'sha256 ab' }];
  const key = await analysisKey({ core: 'c1', settings, files });
  assert.match(key, /^[0-9a-f]{64}$/);
  const reordered = Object.fromEntries(Object.entries(settings).reverse());
  assert.equal(await analysisKey({ core: 'c1', settings: { ...reordered, method: 'pca' }, files }), key);
  const differs = [
    { core: 'c2', settings, files },
    { core: 'c1', settings: { ...settings, sources: 4 }, files },
    { core: 'c1', settings, files: [{ ...files[0], style: 'sad' }] },
    { core: 'c1', settings, files: [{ ...files[0], content: 'sha256 cd' }] },
    { core: 'c1', settings, files: [{ ...files[0], roleEdits: { hip_l: 'Bone3' } }] },
  ];
  for (const other of differs) assert.notEqual(await analysisKey(other), key, JSON.stringify(other));
});

test('an analysis summary survives the shipped JSON exactly (10 demo walks)', async () => {
  const wasm = await loadWasm();
  const demo = { actors: 2, takes: 1 };
  const layout = wasm.demoCorpusLayout(demo);
  const motions = layout.map((_, i) => wasm.generateDemoMotion(demo, i));
  try {
    const files = layout.map((t) => ({ name: t.name, style: t.style, ...wasm.labelFromFileName(t.name, ''), roleEdits: null }));
    const { result, reply } = analyseMotions(wasm, motions, files, { sources: 3, positive: true, restarts: 1, maxIterations: 10 });
    assert.ok(result.synthesisModel && reply.emotion, 'the small analysis has a model and emotion features');
    assert.deepEqual(fromTypedJson(toTypedJson(reply)), reply);
  } finally {
    for (const m of motions) m.delete();
  }
});
