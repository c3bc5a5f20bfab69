// The native command-line tool (build/native/anechoic), run as a user runs it: help and exit
// codes, inspect and analyze --json (docs/cli.md schemas), folders, globs and stdin, CSV and the
// model file, threads giving identical results, and the size limit. Data: the demo corpus the
// tool writes itself, and broken files made here.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync, copyFileSync, mkdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { measureWalk } from '../support/walk-measure.mjs';
import { sharedData } from '../support/wasm.mjs';

const binary = fileURLToPath(new URL('../../build/native/anechoic', import.meta.url));
const skip = existsSync(binary) ? false : `native CLI not built at ${binary} (bash scripts/build-native.sh)`;
let dir;
let corpus;

function run(args, { input } = {}) {
  const r = spawnSync(binary, args, { encoding: 'utf8', input, maxBuffer: 1 << 28 });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}
// Small and quick: the fit's work is fixed by restarts and iterations.
const quick = ['--restarts', '1', '--iterations', '6', '--sweep-iterations', '6', '--quiet'];

before(() => {
  if (skip) return;
  dir = mkdtempSync(join(tmpdir(), 'anechoic-cli-'));
  corpus = join(dir, 'corpus');
  const made = run(['demo', '--out', corpus, '--actors', '2', '--takes', '1']);
  assert.equal(made.status, 0, made.stderr);
});
after(() => dir && rmSync(dir, { recursive: true, force: true }));

test('every subcommand has --help; bad usage exits 2', { skip }, () => {
  const top = run(['--help']);
  assert.equal(top.status, 0);
  for (const command of ['inspect', 'analyze', 'demo', 'cycles']) {
    assert.match(top.stdout, new RegExp(`\\b${command}\\b`));
    const help = run([command, '--help']);
    assert.equal(help.status, 0, command);
    assert.match(help.stdout, /^usage: anechoic /, command);
  }
  assert.equal(run(['analyze']).status, 2);
  assert.equal(run(['analyze', corpus, '--sources', 'three']).status, 2);
  assert.equal(run(['analyze', corpus, '--cycles', 'some']).status, 2);
  assert.equal(run(['inspect', '--frobnicate', corpus]).status, 2);
  assert.equal(run(['no-such-command']).status, 2);
});

test('one parser: every bad option or value is named in the error, exit code 2, nothing written', { skip }, () => {
  const out = join(dir, 'never');
  const cases = [
    [['analyze', corpus, '--frobnicate'], /^anechoic analyze: unknown option '--frobnicate'\n/],
    [['analyze', corpus, '--sources'], /^anechoic analyze: --sources needs a value \(N\)\n/],
    [['analyze', corpus, '--sources', 'three'], /^anechoic analyze: --sources: 'three' is not a whole number in 1\.\.\d+\n/],
    [['analyze', corpus, '--sources', '2.5'], /--sources: '2\.5' is not a whole number/],
    [['analyze', corpus, '--sources', '0'], /--sources: '0' is out of range \(1\.\.\d+\)/],
    [['analyze', corpus, '--samples', '5'], /--samples: '5' is out of range \(8\.\.10000\)/],
    [['analyze', corpus, '--seed', '99999999999999999999999'], /--seed: '9+' is out of range/],
    [['analyze', corpus, '--gamma', '-1'], /--gamma: '-1' is out of range \(>= 0\)/],
    [['analyze', corpus, '--gamma', 'nan'], /--gamma: 'nan' is not a number/],
    [['analyze', corpus, '--cycles', 'some'], /--cycles: 'some' is not one of middle, mean, every, whole/],
    [['analyze', corpus, '--dofs', 'elbow_x'], /--dofs: unknown degree of freedom "elbow_x"/],
    [['analyze', '--json'], /^anechoic analyze: no files given\n/],
    [['synth', 'model.json', '--out', out, '--style', 'angry'], /--style: 'angry' is not NAME=VALUE/],
    [['synth', 'model.json', '--out', out, '--style', 'angry=x'], /--style: 'angry=x' has no number after '='/],
    [['synth', 'model.json', '--out', out, '--fps', '0'], /--fps: '0' is out of range \(10\.\.240\)/],
    [['synth', 'model.json', '--out', out, '--cycles', '51'], /--cycles: '51' is out of range \(1\.\.50\)/],
    [['synth', 'model.json', '--out', out, '--cycles', 'four'], /--cycles: 'four' is not a number/],
    [['synth', '--fit', corpus, '--model-out', out, '--sources', 'x'], /--sources: 'x' is not a whole number/],
    [['synth', 'a.json', 'b.json', '--out', out], /one model file only \(got 'a\.json' and 'b\.json'\)/],
    [['demo', '--out', out, '--actors', '100'], /--actors: '100' is out of range \(1\.\.99\)/],
    [['demo', '--out', out, '--fps', '30'], /--fps: '30' is not one of 60, 120/],
    [['demo', '--out'], /--out needs a value \(DIR\)/],
    [['cycles', '--scale', '-1', corpus], /--scale: '-1' is out of range \(> 0\)/],
    [['cycles', '--scale'], /--scale needs a value/],
    [['inspect', '--frobnicate', corpus], /unknown option '--frobnicate'/],
    [['stimuli', 'design.json', '--model'], /--model needs a value/],
    [['stimuli', 'design.json', '--model', 'm.json', '--out', out, '--videos'], /unknown option '--videos'/],
  ];
  for (const [args, message] of cases) {
    const r = run(args);
    assert.equal(r.status, 2, `${args.join(' ')}: ${r.stderr}`);
    assert.match(r.stderr, message, args.join(' '));
    assert.match(r.stderr, new RegExp(`\\(anechoic ${args[0]} --help lists every option\\)\\n$`));
    assert.equal(r.stdout, '', args.join(' '));
  }
  assert.equal(existsSync(out), false, 'a usage error writes nothing');
});

test('--help is generated from the options the parser accepts: every listed option is known', { skip }, () => {
  let ranges = 0;
  for (const command of ['analyze', 'synth', 'demo', 'cycles', 'inspect', 'stimuli']) {
    const help = run([command, '--help']).stdout;
    const options = [...help.matchAll(/^ {2}(--[a-z-]+)/gm)].map((m) => m[1]).filter((o) => o !== '--help');
    assert.ok(options.length >= 1, command);
    for (const option of options) {
      const r = run([command, option]);
      assert.doesNotMatch(r.stderr, /unknown option/, `${command} ${option}`);
    }
    // A range the parser enforces is the one the help shows.
    for (const [, option, low, high] of help.matchAll(/^ {2}(--[a-z-]+) \S+ .*\[(\d+)\.\.(\d+)\]$/gm)) {
      const above = run([command, option, String(Number(high) + 1)]);
      assert.match(above.stderr, new RegExp(`${option}: '${Number(high) + 1}' is out of range \\(${low}\\.\\.${high}\\)`));
      ++ranges;
    }
  }
  assert.ok(ranges >= 5, `ranges checked: ${ranges}`);
});

test('inspect --json: skeleton, roles, cycles and located diagnostics per file; folders, globs, stdin', { skip }, () => {
  const broken = join(dir, 'broken.bvh');
  const good = readFileSync(join(corpus, 'a01_neutral_1.bvh'), 'utf8');
  writeFileSync(broken, good.replace(/\nMOTION[\s\S]*$/, '\nMOTION\nFrames: 2\nFrame Time: 0.0166667\n1 2 x\n'));
  const r = run(['inspect', '--json', join(corpus, 'a01_*.bvh'), broken]);
  assert.equal(r.status, 1, 'a broken file gives exit code 1');
  const doc = JSON.parse(r.stdout);
  assert.equal(doc.schema, 'anechoic-inspect');
  assert.equal(doc.version, 1);
  assert.equal(doc.files.length, 6); // 5 styles of actor 1, then the broken file
  const first = doc.files[0];
  assert.equal(first.ok, true);
  assert.equal(first.skeleton.joints.length, 21);
  assert.equal(first.roles.knee_l, 'LeftLeg');
  assert.equal(first.gait.usable, true);
  assert.ok(first.gait.keptCycles >= 2, `${first.gait.keptCycles} cycles`);
  assert.ok(first.gait.cycles.every((c) => c.endFrame > c.startFrame));
  assert.ok(Math.abs(first.fps - 60) < 1e-3, String(first.fps));
  const bad = doc.files.at(-1);
  assert.equal(bad.ok, false);
  const error = bad.diagnostics.find((d) => d.severity === 'error');
  assert.ok(error, JSON.stringify(bad.diagnostics));
  assert.ok(error.line > 0 && error.column > 0, JSON.stringify(error));
  assert.equal(error.file, broken);
  assert.deepEqual(doc.summary, { files: 6, errors: 1, unusableForGait: 0 });

  const folder = JSON.parse(run(['inspect', '--json', corpus]).stdout);
  assert.equal(folder.files.length, readdirSync(corpus).length);
  assert.deepEqual(folder.files.map((f) => f.file), [...folder.files.map((f) => f.file)].sort());

  const stdin = run(['inspect', '-'], { input: good });
  assert.equal(stdin.status, 0, stdin.stderr);
  assert.match(stdin.stdout, /^<stdin>: 21 joints/);
  const none = run(['inspect', join(dir, 'nothing-*.bvh')]);
  assert.equal(none.status, 1);
  assert.match(none.stderr, /no file matches this pattern/);
});

test('analyze --json: VAF table per method and n, per-file cycles, emotion model; --csv and --out', { skip }, () => {
  const csv = join(dir, 'csv');
  const model = join(dir, 'model.json');
  const r = run(['analyze', corpus, '--sources', '3', '--positive', '--json', '--csv', csv, '--out', model, ...quick]);
  assert.equal(r.status, 0, r.stderr);
  assert.equal(r.stderr, '', '--quiet keeps stderr empty');
  const doc = JSON.parse(r.stdout);
  assert.equal(doc.schema, 'anechoic-analyze');
  assert.equal(doc.version, 1);
  assert.equal(doc.analysed, true);
  assert.deepEqual([doc.options.sweepRestarts, doc.options.sweepIterations, doc.options.warmSweep], [1, 6, true]);
  assert.equal(doc.dataset.rows, 100);
  assert.equal(doc.dataset.cols, 100);
  const pca = doc.vaf.filter((v) => v.method === 'pca');
  assert.deepEqual(pca.map((v) => v.n), [1, 2, 3, 4, 5, 6, 7, 8]);
  for (let k = 1; k < pca.length; ++k) assert.ok(pca[k].vaf >= pca[k - 1].vaf);
  // The full table: every method refitted for n = 1..8 (the paper's Fig. 1).
  for (const method of ['fastica', 'anechoic', 'anechoic-positive']) {
    assert.deepEqual(doc.vaf.filter((v) => v.method === method).map((v) => v.n), [1, 2, 3, 4, 5, 6, 7, 8], method);
  }
  const fastica = doc.vaf.filter((v) => v.method === 'fastica');
  for (let k = 0; k < 8; ++k) assert.ok(Math.abs(fastica[k].vaf - pca[k].vaf) < 1e-6, 'FastICA with LS weights spans the PCA subspace');
  const anechoic = doc.vaf.find((v) => v.method === 'anechoic-positive' && v.n === 3);
  assert.ok(anechoic.vaf > pca[2].vaf, `anechoic ${anechoic.vaf} vs PCA ${pca[2].vaf}`);
  assert.equal(doc.vafPerDof.length, 10);
  assert.equal(doc.files.length, 10);
  for (const f of doc.files) {
    assert.equal(f.usable, true, f.file);
    assert.ok(f.gait.cycles.length >= 2);
    assert.equal(f.sampleCount, 1);
  }
  assert.equal(doc.emotion.fitted, true, doc.emotion.reason);
  assert.equal(doc.emotion.description.length, 4);
  assert.equal(doc.model.schema, 'anechoic-model');

  assert.equal(doc.model.sources.count, 3);
  assert.equal(doc.model.version, 2);
  // The sources in the core's one JSON form (rows of re, im pairs), the documented formula giving
  // the sampled signals: s_j(t) = (1/P) (Re S_j(0) + 2 sum_k Re(S_j(k) e^{2 pi i k t / P})).
  const { period, bandLimit, coefficients, samples } = doc.model.sources;
  assert.equal(coefficients.length, 3);
  let largest = 0;
  coefficients.forEach((row, j) => {
    assert.equal(row.length, 2 * (bandLimit + 1));
    for (let t = 0; t < period; t += 7) {
      let sum = row[0];
      for (let k = 1; k <= bandLimit; ++k) {
        const angle = (2 * Math.PI * k * t) / period;
        sum += 2 * (row[2 * k] * Math.cos(angle) - row[2 * k + 1] * Math.sin(angle));
      }
      largest = Math.max(largest, Math.abs(sum / period - samples[j][t]));
    }
  });
  assert.ok(largest < 1e-9, `sources from their coefficients differ from the samples by ${largest}`);
  assert.equal(doc.model.emotion.styleEffects.length, 30);
  assert.deepEqual(doc.model.emotion.styles, ['angry', 'fearful', 'happy', 'sad']);

  // --out writes the synthesis model, the file `synth` reads and the app loads.
  const written = JSON.parse(readFileSync(model, 'utf8'));
  assert.equal(written.format, 'anechoic-lab-model');
  assert.equal(written.version, 1);
  assert.deepEqual(written.styles, ['angry', 'fearful', 'happy', 'sad']);
  const walk = join(dir, 'angry.bvh');
  const synth = run(['synth', model, '--style', 'angry=1', '--cycles', '2', '--fps', '30', '--out', walk]);
  assert.equal(synth.status, 0, synth.stderr);
  const bvh = readFileSync(walk, 'utf8');
  assert.match(bvh, /^HIERARCHY\n/);
  assert.ok(Number(/Frames:\s*(\d+)/.exec(bvh)[1]) > 30, 'two cycles at 30 fps');

  assert.deepEqual(readdirSync(csv).sort(), ['X.csv', 'delays.csv', 'emotion.csv', 'sources.csv', 'weights.csv']);
  const X = readFileSync(join(csv, 'X.csv'), 'utf8').trim().split('\n');
  assert.equal(X.length, 101);
  assert.equal(X[0].split(',').length, 4 + 100);
  assert.match(X[1], /^0,.*a01_angry_1\.bvh,-?\d+,hip_l\.flexion,/);
  const weights = readFileSync(join(csv, 'weights.csv'), 'utf8').trim().split('\n');
  assert.equal(weights.length, 101);
  assert.ok(weights.slice(1).every((line) => line.split(',').slice(4).every((v) => Number(v) >= 0)), 'positive weights');
  const emotion = readFileSync(join(csv, 'emotion.csv'), 'utf8').trim().split('\n');
  assert.equal(emotion[0], 'dof,source,neutral,angry,fearful,happy,sad');
  assert.equal(emotion.length, 31);
});

// synth --json and --report on `model`: the report's slip, balance and penetration are what
// walk-measure.mjs (three.js, none of the C++) measures on the BVH written. three.js keeps keyframes
// as float32: agreement to 0.01 cm/s (measured: within 0.0015).
function expectReportAgrees(model, vectors) {
  const walk = join(dir, 'report.bvh');
  for (const styles of vectors) {
    const args = ['synth', model, '--cycles', '6', '--fps', '60', '--out', walk, ...styles.flatMap((s) => ['--style', s])];
    const r = run([...args, '--json']);
    assert.equal(r.status, 0, r.stderr);
    const doc = JSON.parse(r.stdout);
    assert.equal(doc.schema, 'anechoic-synth');
    assert.equal(doc.version, 2);
    assert.equal(doc.plausibility.rangeOf, 'recordings');
    const p = doc.plausibility;
    assert.match(p.grade, /^(green|amber|red)$/);
    assert.deepEqual(p.checks.map((c) => c.name),
      ['slip', 'penetration', 'clearance', 'stance symmetry', 'step symmetry', 'stride', 'speed', 'range']);
    const m = measureWalk(readFileSync(walk, 'utf8'));
    const label = styles.join(' + ') || 'neutral';
    assert.ok(Math.abs(m.slipMedian - p.slip.median) < 0.01, `${label}: ${m.slipMedian} vs ${p.slip.median}`);
    assert.ok(Math.abs(m.slip90 - p.slip.p90) < 0.01, `${label}: ${m.slip90} vs ${p.slip.p90}`);
    assert.ok(Math.abs(m.balance - p.balance) < 1e-9, `${label}: ${m.balance} vs ${p.balance}`);
    assert.ok(Math.abs(m.penetration - p.penetration) < 0.001, `${label}: ${m.penetration} vs ${p.penetration}`);
    assert.equal(doc.frames, m.frames);
    const text = run([...args, '--report']);
    assert.equal(text.status, 0, text.stderr);
    assert.match(text.stdout, new RegExp(`\\nplausibility: ${p.grade}: `));
    assert.match(text.stdout, /\n {2}(green|amber|red)\tslip: stance feet slip \d+\.\d cm\/s median/);
  }
}

// The model written by the analyze --json test above (2 actors x 5 styles, a quick fit).
test('synth --report and --json on a demo model: the plausibility report measures as walk-measure.mjs (three.js)', { skip }, () => {
  const model = join(dir, 'model.json');
  assert.ok(existsSync(model), 'the analyze --json test writes the model');
  expectReportAgrees(model, [[], ['angry=1'], ['angry=0.5', 'sad=0.5'], ['sad=2']]);
});

const bandai = join(sharedData, 'bandai-d1-walk');
test('synth --report and --json on a Bandai model (5 recorded walks): the report measures as walk-measure.mjs', {
  skip: skip || (existsSync(bandai) ? false : `shared data absent at ${sharedData}`),
}, () => {
  const files = ['normal_001', 'angry_001', 'angry_002', 'sad_001', 'sad_002'].map((s) => join(bandai, `dataset-1_walk_${s}.bvh`));
  const model = join(dir, 'bandai-model.json');
  const fit = run(['analyze', ...files, '--sources', '3', '--positive', '--no-sweep', '--out', model, ...quick]);
  assert.equal(fit.status, 0, fit.stderr);
  expectReportAgrees(model, [[], ['angry=1'], ['angry=0.5', 'sad=0.5']]);
});

test('analyze: the text report, and --threads gives the same numbers as one thread', { skip }, () => {
  const one = run(['analyze', corpus, '--threads', '1', '--restarts', '2', '--iterations', '5', '--json', '--quiet']);
  const two = run(['analyze', corpus, '--threads', '2', '--restarts', '2', '--iterations', '5', '--json', '--quiet']);
  assert.equal(one.status, 0, one.stderr);
  const a = JSON.parse(one.stdout);
  const b = JSON.parse(two.stdout);
  assert.equal(a.options.threads, 1);
  assert.equal(b.options.threads, 2);
  delete a.options.threads;
  delete b.options.threads;
  assert.deepEqual(a, b);

  const text = run(['analyze', corpus, ...quick.filter((a) => a !== '--quiet')]);
  assert.equal(text.status, 0, text.stderr);
  assert.match(text.stdout, /^data: 10 usable of 10 files, X = 100 x 100/);
  assert.match(text.stdout, /\nPCA +0\.\d{4} /);
  assert.match(text.stdout, /\nanechoic +0\.\d{4}/);
  assert.match(text.stdout, /\nemotion model: gamma /);
  assert.match(text.stderr, /analyze: separation/, 'progress on stderr');
});

test('analyze: unusable and broken files are reported, the rest analysed; too large an X is refused', { skip }, () => {
  const mixed = join(dir, 'mixed');
  mkdirSync(mixed);
  for (const f of readdirSync(corpus)) copyFileSync(join(corpus, f), join(mixed, f));
  const good = readFileSync(join(corpus, 'a01_neutral_1.bvh'), 'utf8');
  const header = good.slice(0, good.indexOf('Frames:'));
  const firstFrame = good.split('\n').find((l) => /^-?\d/.test(l.trim()) && l.trim().split(/\s+/).length > 20);
  writeFileSync(join(mixed, 'a03_neutral_1.bvh'), `${header}Frames: 2\nFrame Time: 0.0166667\n${firstFrame}\n${firstFrame}\n`);
  writeFileSync(join(mixed, 'a04_neutral_1.bvh'), 'HIERARCHY\nROOT Hips\n{\n');
  const r = run(['analyze', mixed, '--json', ...quick]);
  assert.equal(r.status, 1);
  const doc = JSON.parse(r.stdout);
  assert.equal(doc.analysed, true);
  assert.equal(doc.dataset.rows, 100);
  const still = doc.files.find((f) => f.file.endsWith('a03_neutral_1.bvh'));
  assert.equal(still.usable, false);
  assert.match(still.reason, /cycle/);
  const broken = doc.files.find((f) => f.file.endsWith('a04_neutral_1.bvh'));
  assert.equal(broken.ok, false);
  assert.ok(broken.diagnostics.some((d) => d.severity === 'error' && d.line > 0));

  const large = run(['analyze', corpus, '--max-values', '9999', ...quick]);
  assert.equal(large.status, 1);
  assert.match(large.stderr, /100 rows x 100 samples = 10,000 values; the limit is 9,999 values/);
  const largeJson = JSON.parse(run(['analyze', corpus, '--max-values', '9999', '--json', ...quick]).stdout);
  assert.equal(largeJson.analysed, false);
  assert.match(largeJson.error, /the limit is 9,999 values/);
});

test('--json is valid UTF-8 whatever the file names: bytes that are not UTF-8 become U+FFFD', { skip }, () => {
  // A process argument cannot carry such bytes, so the tool finds the file in a folder.
  const folder = join(dir, 'odd');
  mkdirSync(folder);
  copyFileSync(join(corpus, readdirSync(corpus)[0]), Buffer.concat([Buffer.from(`${folder}/odd-`), Buffer.from([0xff, 0xfe]), Buffer.from('.bvh')]));
  const r = spawnSync(binary, ['inspect', '--json', folder], { maxBuffer: 1 << 26 });
  assert.equal(r.status, 0, String(r.stderr));
  const text = new TextDecoder('utf-8', { fatal: true }).decode(r.stdout); // throws on invalid UTF-8
  assert.match(JSON.parse(text).files[0].file, /odd-\uFFFD\uFFFD\.bvh$/);
  rmSync(folder, { recursive: true });
});
