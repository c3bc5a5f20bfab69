// The CLI's --labels RULE|FILE (analyze, inspect) and the wasm's parseLabels / labelsFromFile:
// the same rules (gait/labels.hpp) on files this test makes from the demo corpus, renamed to
// layouts the default guess reads wrong.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { loadWasm } from '../support/wasm.mjs';

const binary = fileURLToPath(new URL('../../build/native/anechoic', import.meta.url));
const skip = existsSync(binary) ? false : `native CLI not built at ${binary} (bash scripts/build-native.sh)`;
const wasm = await loadWasm();
const quick = ['--restarts', '1', '--iterations', '6', '--quiet', '--no-sweep', '--no-emotion', '--threads', '1'];
let dir;
let renamed; // <style>_<actor digits>_<take>.bvh, e.g. neutral_01_001.bvh
let folders; // <style>/<actor>_<take>.bvh

function run(args) {
  const r = spawnSync(binary, args, { encoding: 'utf8', maxBuffer: 1 << 28 });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

before(() => {
  if (skip) return;
  dir = mkdtempSync(join(tmpdir(), 'anechoic-labels-'));
  const corpus = join(dir, 'corpus');
  assert.equal(run(['demo', '--out', corpus, '--actors', '2', '--takes', '1']).status, 0);
  renamed = join(dir, 'renamed');
  folders = join(dir, 'folders');
  mkdirSync(renamed);
  for (const name of readdirSync(corpus)) {
    const [actor, style, take] = name.replace('.bvh', '').split('_');
    copyFileSync(join(corpus, name), join(renamed, `${style}_${actor.slice(1)}_00${take}.bvh`));
    mkdirSync(join(folders, style), { recursive: true });
    copyFileSync(join(corpus, name), join(folders, style, `${actor}_${take}.bvh`));
  }
});
after(() => dir && rmSync(dir, { recursive: true, force: true }));

const labelsOf = (doc) => Object.fromEntries(doc.files.map((f) => [f.file.split('/').slice(-2).join('/'), f.label]));

test('analyze --labels style_actor_take reads neutral_01_001.bvh as style neutral, actor 01', { skip }, () => {
  const guessed = JSON.parse(run(['analyze', renamed, '--json', ...quick]).stdout);
  assert.equal(labelsOf(guessed)['renamed/neutral_01_001.bvh'].style, '01', 'the default guess is wrong here');
  const r = run(['analyze', renamed, '--labels', 'style_actor_take', '--json', ...quick]);
  assert.equal(r.status, 0, r.stderr);
  const labels = labelsOf(JSON.parse(r.stdout));
  assert.deepEqual(labels['renamed/neutral_01_001.bvh'], { actor: '01', style: 'neutral', take: '001' });
  assert.deepEqual(labels['renamed/sad_02_001.bvh'], { actor: '02', style: 'sad', take: '001' });
  const regex = run(['analyze', renamed, '--labels', '(?<style>[a-z]+)_(?<actor>\\d+)_(?<take>\\d+)', '--json', ...quick]);
  assert.deepEqual(labelsOf(JSON.parse(regex.stdout)), labels, 'the regular expression gives the same labels');
});

test('a file the rule does not match is unusable, named; a bad rule is a usage error', { skip }, () => {
  const r = run(['analyze', renamed, '--labels', '{style}-{actor}-{take}', '--json', ...quick]);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /no usable trial/);
  assert.match(r.stderr, /"sad_02_001\.bvh" does not match the label pattern "\{style\}-\{actor\}-\{take\}"/);
  const bad = run(['analyze', renamed, '--labels', '(?<actor>\\d+)_(?<take>\\d+)', ...quick]);
  assert.equal(bad.status, 2);
  assert.match(bad.stderr, /--labels: .*label regular expression .*no \(\?<style>\.\.\.\) group/);
  const ins = run(['inspect', '--json', '--labels', 'actor_style_take', join(renamed, 'sad_01_001.bvh'), join(folders, 'sad', 'a01_1.bvh')]);
  assert.equal(ins.status, 1, 'a file without a label is an error of inspect');
  const doc = JSON.parse(ins.stdout);
  assert.deepEqual(doc.files[0].label, { actor: 'sad', style: '01', take: '001' });
  assert.match(doc.files[1].label.error, /"a01_1\.bvh" does not match the label rule actor_style_take: its name has 2 parts/);
});

test('--labels folder and a CSV label file; a row naming no file stops with its line', { skip }, () => {
  const byFolder = run(['analyze', folders, '--labels', 'folder', '--json', ...quick]);
  assert.equal(byFolder.status, 0, byFolder.stderr);
  assert.deepEqual(labelsOf(JSON.parse(byFolder.stdout))['happy/a02_1.bvh'], { actor: 'a02', style: 'happy', take: '1' });

  const csv = join(dir, 'labels.csv');
  const rows = readdirSync(renamed).filter((n) => !n.startsWith('sad_02'));
  writeFileSync(csv, 'file,style,actor\n' + rows.map((n) => `${n},${n.split('_')[0]},s${n.split('_')[1]}`).join('\n') + '\n');
  const r = run(['analyze', renamed, '--labels', csv, '--json', ...quick]);
  assert.equal(r.status, 1, 'a file the label file does not name is unusable');
  const doc = JSON.parse(r.stdout);
  const missing = doc.files.find((f) => f.file.endsWith('sad_02_001.bvh'));
  assert.equal(missing.usable, false);
  assert.equal(missing.reason, `no row of ${csv} names "sad_02_001.bvh"`);
  assert.deepEqual(labelsOf(doc)['renamed/happy_01_001.bvh'], { actor: 's01', style: 'happy', take: '' });

  writeFileSync(csv, 'file,style\nneutral_01_001.bvh,neutral\nnobody.bvh,sad\n');
  const stray = run(['analyze', renamed, '--labels', csv, ...quick]);
  assert.equal(stray.status, 1);
  assert.match(stray.stderr, /labels\.csv line 3: "nobody\.bvh" is none of the 10 files given/);
});

test('synth --fit --labels: the model has the styles the rule reads', { skip }, () => {
  const model = join(dir, 'model.json');
  const guessed = run(['synth', '--fit', renamed, '--model-out', model, '--sources', '2']);
  assert.equal(guessed.status, 1, 'the default guess reads actors as styles: no neutral walk');
  assert.match(guessed.stderr, /no neutral walk/);
  const r = run(['synth', '--fit', renamed, '--labels', 'style_actor_take', '--model-out', model, '--sources', '2']);
  assert.equal(r.status, 0, r.stderr);
  const m = JSON.parse(readFileSync(model, 'utf8'));
  assert.equal(m.neutral, 'neutral');
  assert.deepEqual(m.styles, ['angry', 'fearful', 'happy', 'sad']);
});

test('wasm parseLabels and labelsFromFile give the CLI rules', () => {
  const names = ['neutral_01_000.bvh', 'walk_sad_050_050.bvh', 'data/happy/anna_2.bvh'];
  assert.equal(wasm.parseLabels(names, '')[0].style, '01', 'the default guess');
  assert.deepEqual(wasm.parseLabels(names, 'style_actor_take').slice(0, 2), [
    { actor: '01', style: 'neutral', take: '000' },
    { actor: '050', style: 'walk_sad', take: '050' },
  ]);
  assert.deepEqual(wasm.parseLabels(names, 'walk_(?<style>[a-z]+)_(?<actor>\\d+)_(?<take>\\d+)')[1], { actor: '050', style: 'sad', take: '050' });
  assert.deepEqual(wasm.parseLabels(names, 'folder')[2], { actor: 'anna', style: 'happy', take: '2' });
  assert.match(wasm.parseLabels(names, 'folder')[0].error, /"neutral_01_000\.bvh" is not in a folder/);
  assert.throws(() => wasm.parseLabels(names, '(?<mood>\\w+)'), /unknown group \(\?<mood>\)/);
  const table = JSON.stringify([{ file: 'neutral_01_000.bvh', style: 'neutral', actor: '01', take: 0 }, { file: 'anna_2', style: 'happy' }]);
  const fromFile = wasm.labelsFromFile(names, table, 'labels.json');
  assert.deepEqual(fromFile[0], { actor: '01', style: 'neutral', take: '0' });
  assert.equal(fromFile[1].error, 'no row of labels.json names "walk_sad_050_050.bvh"');
  assert.deepEqual(fromFile[2], { actor: '', style: 'happy', take: '' });
  assert.throws(() => wasm.labelsFromFile(names, 'file,style\nx.bvh,sad\n', 'l.csv'), /l\.csv line 2: "x\.bvh" is none of the 3 files given/);
});
