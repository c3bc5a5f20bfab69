// `anechoic stimuli` as a lab scripts it: a 12-stimulus design on a model fitted to the demo corpus
// writes CSV, BVH and the manifests; the SHA-256 the manifest records are those of the files
// (checked here with node:crypto); regenerating from the manifest gives the same hashes; a
// tampered, newer-version or malformed manifest and a different model are refused with a message.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { twelveStimuliDesign } from '../support/stimuli.mjs';

const binary = fileURLToPath(new URL('../../build/native/anechoic', import.meta.url));
const skip = existsSync(binary) ? false : `native CLI not built at ${binary} (bash scripts/build-native.sh)`;
let dir;
let model;

function run(args) {
  const r = spawnSync(binary, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}
const sha256 = (path) => createHash('sha256').update(readFileSync(path)).digest('hex');

before(() => {
  if (skip) return;
  dir = mkdtempSync(join(tmpdir(), 'anechoic-stimuli-'));
  assert.equal(run(['demo', '--out', join(dir, 'corpus'), '--actors', '2', '--takes', '1']).status, 0);
  model = join(dir, 'model.json');
  const fit = run(['synth', '--fit', join(dir, 'corpus'), '--model-out', model, '--seed', '1']);
  assert.equal(fit.status, 0, fit.stderr);
  writeFileSync(join(dir, 'design.json'), JSON.stringify(twelveStimuliDesign));
});
after(() => dir && rmSync(dir, { recursive: true, force: true }));

test('a 12-stimulus design: files, manifest hashes, regeneration from the manifest', { skip }, () => {
  const out = join(dir, 'set');
  const made = run(['stimuli', join(dir, 'design.json'), '--model', model, '--out', out]);
  assert.equal(made.status, 0, made.stderr);
  const manifest = JSON.parse(readFileSync(join(out, 'manifest.json'), 'utf8'));
  assert.equal(manifest.format, 'anechoic-lab-stimuli');
  assert.equal(manifest.model.sha256, sha256(model));
  assert.equal(manifest.app.version, JSON.parse(readFileSync(new URL('../../package.json', import.meta.url))).version);
  assert.equal(manifest.stimuli.length, 12);
  for (const s of manifest.stimuli) {
    assert.equal(sha256(join(out, s.files.csv)), s.sha256.csv, s.id);
    assert.equal(sha256(join(out, s.files.bvh)), s.sha256.bvh, s.id);
    assert.equal(s.frames, 30);
    const csv = readFileSync(join(out, s.files.csv), 'utf8').split('\n');
    assert.match(csv[0], new RegExp(`^# anechoic-lab stimulus ${s.id}: 30 frames at 30\\.000000 fps`));
    assert.equal(csv.length - 3, 30 * s.dots, 'one row per dot per frame');
    const bvh = readFileSync(join(out, s.files.bvh), 'utf8');
    assert.match(bvh, /Frames:\s+30\s/);
  }
  assert.equal(manifest.stimuli[0].dots, 25, '15 walker + 10 noise dots');
  assert.equal(manifest.stimuli[1].dots, 6, 'lifetime dots only');
  assert.equal(readFileSync(join(out, 'manifest.csv'), 'utf8').trim().split('\n').length, 13);

  const again = run(['stimuli', join(out, 'manifest.json'), '--model', model, '--out', join(dir, 'again'), '--no-bvh']);
  assert.equal(again.status, 0, again.stderr);
  assert.match(again.stdout, /12 of 12 CSV SHA-256 equal to the manifest's/);
  for (const s of manifest.stimuli) assert.equal(sha256(join(dir, 'again', s.files.csv)), s.sha256.csv);
});

test('untrusted manifests and a different model are refused with a message', { skip }, () => {
  const out = join(dir, 'set');
  const manifest = JSON.parse(readFileSync(join(out, 'manifest.json'), 'utf8'));
  const attempt = (doc, name, modelPath = model) => {
    const path = join(dir, name);
    writeFileSync(path, typeof doc === 'string' ? doc : JSON.stringify(doc));
    return run(['stimuli', path, '--model', modelPath, '--out', join(dir, `out-${name}`)]);
  };
  const newer = attempt({ ...manifest, version: 3 }, 'newer.json');
  assert.equal(newer.status, 1);
  assert.match(newer.stderr, /newer\.json: error: version: the file is version 3, made by a newer Anechoic Lab/);
  const broken = attempt('{"format": "anechoic-lab-stimuli",\n "version": 1,, }', 'broken.json');
  assert.equal(broken.status, 1);
  assert.match(broken.stderr, /broken\.json:2:\d+: error: not valid JSON/);
  const tampered = structuredClone(manifest);
  tampered.stimuli[4].parameters.elevationDeg = 30;
  const edited = attempt(tampered, 'tampered.json');
  assert.equal(edited.status, 1);
  assert.match(edited.stderr, /stimuli\[4\]\.parameters differ from what the manifest's design gives for s005/);
  const wrongHash = structuredClone(manifest);
  wrongHash.stimuli[2].sha256.csv = '0'.repeat(64);
  const differs = attempt(wrongHash, 'hash.json');
  assert.equal(differs.status, 1);
  assert.match(differs.stderr, /s003\.csv: SHA-256 [0-9a-f]{64} differs from the manifest's 0{64}/);
  const otherModel = join(dir, 'other-model.json');
  writeFileSync(otherModel, readFileSync(model, 'utf8') + ' ');
  const wrongModel = attempt(manifest, 'manifest-copy.json', otherModel);
  assert.equal(wrongModel.status, 1);
  assert.match(wrongModel.stderr, /this model's SHA-256 is [0-9a-f]{64}, the manifest was made with/);
  const usage = run(['stimuli', join(dir, 'design.json')]);
  assert.equal(usage.status, 2);
});

test('display as a design factor: dots and mannequin share their coordinates; dot-only manipulations are refused with the mannequin', { skip }, () => {
  const design = { format: 'anechoic-lab-stimulus-design', version: 2, base: { duration: 0.2, durationUnit: 's', fps: 30, inverted: true },
    factors: [{ name: 'shown', parameter: 'display', levels: ['dots', 'mannequin'] }] };
  writeFileSync(join(dir, 'display.json'), JSON.stringify(design));
  const made = run(['stimuli', join(dir, 'display.json'), '--model', model, '--out', join(dir, 'display'), '--no-bvh']);
  assert.equal(made.status, 0, made.stderr);
  const manifest = JSON.parse(readFileSync(join(dir, 'display', 'manifest.json'), 'utf8'));
  assert.equal(manifest.version, 2);
  assert.deepEqual(manifest.stimuli.map((st) => st.parameters.display), ['dots', 'mannequin']);
  const rows = (st) => readFileSync(join(dir, 'display', st.files.csv), 'utf8').split('\n').slice(1).join('\n');
  assert.equal(rows(manifest.stimuli[1]), rows(manifest.stimuli[0]), 'the same dots, shown two ways (the first line names the id)');
  assert.match(readFileSync(join(dir, 'display', 'manifest.csv'), 'utf8').split('\n')[0], /(^|,)display(,|$)/);
  writeFileSync(join(dir, 'noisy.json'), JSON.stringify({ ...design, base: { ...design.base, noiseDots: 5 } }));
  const noisy = run(['stimuli', join(dir, 'noisy.json'), '--model', model, '--out', join(dir, 'noisy')]);
  assert.equal(noisy.status, 1);
  assert.match(noisy.stderr, /display: the mannequin shows the walker's body: spatialScramble, phaseScramble, lifetimeDots and noiseDots are dot-only manipulations/);
});
