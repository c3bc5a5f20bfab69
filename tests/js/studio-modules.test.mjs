// The stimulus studio's page modules that need no browser: the design table's level reader and the
// "Show as" choice, the refresh-rate measurement and its sentence, and the reader of the files a
// person opens to regenerate a set (untrusted: sizes, which file is the manifest, which the model).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { zipSync, strToU8 } from 'fflate';
import { parseLevels, parameterChoices } from '../../web/studio/design-table.js';
import { parameterGroups, dotOnlyFields } from '../../web/studio/parameter-fields.js';
import { measureRefreshRate, fpsFit, describeFit } from '../../web/studio/refresh-rate.js';
import { readManifestFiles } from '../../web/studio/manifest-files.js';

test('levels are read as a person types them', () => {
  assert.deepEqual(parseLevels('0, 0.5, 1', 'angry'), [0, 0.5, 1]);
  assert.deepEqual(parseLevels('troje15, all', 'dots'), ['troje15', 'all']);
  assert.deepEqual(parseLevels('true,false', 'f'), [true, false]);
  assert.deepEqual(parseLevels('[{"inverted": true}, {}]', 'm'), [{ inverted: true }, {}]);
  assert.throws(() => parseLevels('[{"inverted": tru}]', 'manipulation'), /factor 'manipulation': the levels are not a valid JSON array/);
  assert.throws(() => parseLevels('[', 'm'), /not a valid JSON array/);
});

test('"Show as" is a form field and a design-table factor; the fields it disables are the dot-only manipulations of the form', () => {
  const fields = parameterGroups.flatMap(([, group]) => group);
  const display = fields.find((f) => f.name === 'display');
  assert.deepEqual(display.options.map(([value]) => value), ['dots', 'mannequin']);
  assert.ok(parameterChoices([]).some(([parameter]) => parameter === 'display'));
  for (const name of dotOnlyFields) assert.ok(fields.some((f) => f.name === name), `${name} is a field of the form`);
  assert.deepEqual([...dotOnlyFields].sort(), ['lifetimeDots', 'lifetimeFrames', 'noiseDots', 'noisePhase', 'noiseRegion', 'phaseScramble', 'spatialScramble']);
});

test('the refresh rate is the median animation-frame interval', async () => {
  // 59.94 Hz with one long frame (a hiccup) among 60 intervals.
  let t = 0;
  let n = 0;
  const raf = (f) => queueMicrotask(() => f((t += ++n === 30 ? 40 : 1000 / 59.94)));
  const { hz, intervals } = await measureRefreshRate(60, raf);
  assert.equal(intervals, 60);
  assert.ok(Math.abs(hz - 59.94) < 1e-9, `${hz}`);
  assert.deepEqual(fpsFit(30, 59.94), { perFrame: 1.998, divides: true, whole: 2 });
  assert.equal(fpsFit(25, 60).divides, false);
  assert.equal(fpsFit(24, 144).divides, true);
  assert.equal(describeFit(30, 60), 'This display refreshes at 60.0 Hz (measured): 30 fps divides it, each frame is shown for 2 refreshes.');
  assert.match(describeFit(25, 60), /25 fps does not divide it \(2\.40 refreshes per frame\).*2 or 3 refreshes.*e\.g\. 30\.0 fps/);
  assert.match(describeFit(120, 60), /120 fps is faster than the display/);
});

const manifest = JSON.stringify({ format: 'anechoic-lab-stimuli', version: 1, model: { file: 'walk-model.json', sha256: 'x' } });
const file = (name, text) => new File([text], name);

test('opened files: the manifest by its format, the model by the name it records, or the set zip', async () => {
  const two = await readManifestFiles([file('walk-model.json', '{"m": 1}'), file('m.json', manifest)]);
  assert.equal(two.manifestText, manifest);
  assert.equal(two.modelText, '{"m": 1}');
  assert.equal(two.modelFile, 'walk-model.json');
  const zip = zipSync({ 'set/manifest.json': strToU8(manifest), 'set/walk-model.json': strToU8('{"m": 2}'), 'set/design.json': strToU8('{}'),
    'set/s001.csv': strToU8('frame') });
  const fromZip = await readManifestFiles([file('stimuli_1.zip', zip)]);
  assert.equal(fromZip.modelText, '{"m": 2}');
});

test('opened files are refused with the reason: too large, no manifest, two manifests, no model, a broken zip', async () => {
  const huge = { name: 'manifest.json', size: 65 * 1024 * 1024, text: () => assert.fail('read before its size was checked') };
  await assert.rejects(readManifestFiles([huge]), /manifest\.json is too large \(68 MB\)/);
  await assert.rejects(readManifestFiles([file('model.json', '{}')]), /no stimulus manifest/);
  await assert.rejects(readManifestFiles([file('a.json', manifest), file('b.json', manifest)]), /more than one stimulus manifest/);
  await assert.rejects(readManifestFiles([file('manifest.json', manifest)]), /the model file is missing: open walk-model\.json together with manifest\.json/);
  await assert.rejects(readManifestFiles([file('set.zip', 'not a zip')]), /the zip cannot be read/);
});
