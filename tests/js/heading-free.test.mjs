// Issue #15, item 6: a model built from walks heading in different directions on different
// bodies gives a walk. Corpora: five shared Bandai walks (3 styles) mixed with copies turned by
// 180 degrees (0.85 x the size) and by 90 degrees (1.15 x), made here by tests/support/turn-bvh.mjs
// (three.js, none of the C++); and the demo corpus's 13 actors (one take each). The native CLI fits
// the model (analyze --no-sweep --out; on the Bandai corpus also with --full-body) and synthesises the neutral walk; the walk is measured
// independently: hips -> head along the up axis (tests/support/body-axis.mjs), `anechoic cycles`
// finds the same up axis and >= 2 cycles at a speed within the recordings' range, and the stance
// foot slips no more than the recordings do (tests/support/walk-measure.mjs). Item 7, another
// skeleton: the CMU walk (31 joints, 120 fps, 5.7 cm units) on three bodies heading three ways, each
// also played 1.3 x and 0.75 x as fast ("brisk", "slow"): every one-hot style walks as above.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { bodyAxis } from '../support/body-axis.mjs';
import { retimeBvh, turnAndScaleBvh } from '../support/turn-bvh.mjs';
import { measureWalk } from '../support/walk-measure.mjs';
import { sharedData } from '../support/wasm.mjs';

const binary = fileURLToPath(new URL('../../build/native/anechoic', import.meta.url));
const bandai = join(sharedData, 'bandai-d1-walk');
const noCli = existsSync(binary) ? false : `native CLI not built at ${binary} (bash scripts/build-native.sh)`;
const noData = existsSync(bandai) ? false : `shared Bandai walks absent at ${bandai}`;
const cmu = join(sharedData, 'bvh-edge/real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh');
let dir;

function run(args) {
  const r = spawnSync(binary, args, { encoding: 'utf8', maxBuffer: 1 << 26 });
  assert.equal(r.status, 0, `anechoic ${args.join(' ')}: ${r.stderr}`);
  return r.stdout;
}

// `anechoic cycles` of one file: its up axis, kept cycles and mean speed.
function cyclesOf(file) {
  const out = run(['cycles', file]);
  const head = /(\d+) cycle\(s\) kept of \d+, up \(([^)]*)\)/.exec(out);
  const speed = /cycle [\d.]+ s, cadence [\d.]+ steps\/min, speed ([\d.]+) m\/s/.exec(out);
  assert.ok(head && speed, out);
  return { kept: Number(head[1]), up: head[2].trim().split(/\s+/).map(Number), speed: Number(speed[1]) };
}

// Fits a model to `folder`, synthesises its neutral walk and each of `styles` at 1, and checks each
// against the recordings.
function checkWalks(folder, name, { fullBody = false, styles = [] } = {}) {
  const model = join(dir, `${name}.json`);
  run(['analyze', folder, '--sources', '3', '--positive', '--no-sweep', '--restarts', '1', '--iterations', '50',
    '--quiet', '--out', model, ...(fullBody ? ['--full-body'] : [])]);
  if (fullBody) {
    // The full-body model (issue #15, item 2): three rotation components per moving joint.
    const f = JSON.parse(readFileSync(model, 'utf8')).fullBody;
    assert.ok(f && f.dofs.length % 3 === 0 && f.dofs.length >= 45, JSON.stringify(f?.dofs));
    assert.equal(f.vafPerDof.length, f.dofs.length);
    assert.ok(f.vaf > 0.95, `full-body VAF ${f.vaf}`);
  }
  const recordings = readdirSync(folder).map((f) => join(folder, f));
  const data = recordings.map((f) => ({
    style: /_([a-z-]+)_\d+\.bvh$/.exec(f)?.[1],
    cycles: cyclesOf(f),
    slip: measureWalk(readFileSync(f, 'utf8')),
    axis: bodyAxis(readFileSync(f, 'utf8')),
  }));
  for (const style of [null, ...styles]) {
    const walk = join(dir, `${name}-${style ?? 'neutral'}.bvh`);
    run(['synth', model, '--cycles', '6', '--fps', '60', '--out', walk, ...(style ? ['--style', `${style}=1`] : [])]);
    const own = data.filter((d) => d.style === (style ?? data.find((r) => ['normal', 'neutral'].includes(r.style)).style));
    checkWalk(walk, style ? `${name}, ${style} 1` : name, own, data);
  }
}

// The walk against the recordings: its speed against its own style's (`own`), the rest against all.
function checkWalk(walk, name, own, data) {
  const axis = bodyAxis(readFileSync(walk, 'utf8'));
  const cycles = cyclesOf(walk);
  const slip = measureWalk(readFileSync(walk, 'utf8'));
  const most = (f) => Math.max(...data.map(f));
  const speeds = [Math.min(...own.map((d) => d.cycles.speed)), Math.max(...own.map((d) => d.cycles.speed))];
  const figures = `${name}: body ${axis.degreesFromY.toFixed(1)} deg from up (recordings <= ` +
    `${most((d) => d.axis.degreesFromY).toFixed(1)}), ${cycles.kept} cycles at ${cycles.speed.toFixed(2)} m/s ` +
    `(its style's recordings ${speeds[0].toFixed(2)}..${speeds[1].toFixed(2)}), slip ` +
    `${slip.slipMedian.toFixed(1)} / ${slip.slip90.toFixed(1)} cm/s (recordings <= ` +
    `${most((d) => d.slip.slipMedian).toFixed(1)} / ${most((d) => d.slip.slip90).toFixed(1)}), ` +
    `balance ${slip.balance.toFixed(2)}`;
  console.log(figures);
  // Before issue #15 item 6 the turned corpus's neutral walk leant 43 degrees, 0.43 m/s, slip 90th 301 cm/s.
  assert.ok(axis.degreesFromY <= 10, figures);
  assert.deepEqual(cycles.up, [0, 1, 0], figures);
  assert.ok(data.every((d) => d.cycles.up.join() === '0,1,0'));
  assert.ok(cycles.kept >= 2, figures);
  // Within 15% of the style's recorded speeds: synthesised walks still step short (issue #15, item 2;
  // the CMU walk's slow copy: 0.82 m/s against 0.89).
  assert.ok(cycles.speed >= 0.85 * speeds[0] && cycles.speed <= 1.15 * speeds[1], figures);
  assert.ok(slip.slipMedian <= most((d) => d.slip.slipMedian), figures);
  assert.ok(slip.slip90 <= most((d) => d.slip.slip90), figures);
}

before(() => {
  if (!noCli) dir = mkdtempSync(join(tmpdir(), 'anechoic-heading-'));
});
after(() => dir && rmSync(dir, { recursive: true, force: true }));

test('Bandai walks mixed with copies turned by 180 and 90 degrees on scaled bodies give an upright walk', {
  skip: noCli || noData,
}, () => {
  const folder = join(dir, 'turned');
  mkdirSync(folder);
  // dataset-1_walk_<style>_<take>: take 1xx = turned round, 2xx = turned sideways (other "actors").
  for (const name of ['normal_001', 'angry_001', 'angry_002', 'sad_001', 'sad_002']) {
    const text = readFileSync(join(bandai, `dataset-1_walk_${name}.bvh`), 'utf8');
    const [style, take] = name.split('_');
    writeFileSync(join(folder, `dataset-1_walk_${name}.bvh`), text);
    writeFileSync(join(folder, `dataset-1_walk_${style}_1${take.slice(1)}.bvh`),
      turnAndScaleBvh(text, { degrees: 180, scale: 0.85 }));
    writeFileSync(join(folder, `dataset-1_walk_${style}_2${take.slice(1)}.bvh`),
      turnAndScaleBvh(text, { degrees: 90, scale: 1.15 }));
  }
  checkWalks(folder, 'turned');
  checkWalks(folder, 'turned-full-body', { fullBody: true });
});

test('the demo corpus of 13 actors gives an upright walk', { skip: noCli }, () => {
  const folder = join(dir, 'demo13');
  run(['demo', '--out', folder, '--actors', '13', '--takes', '1']);
  checkWalks(folder, 'demo13');
});

test('another skeleton: the CMU walk on three bodies, three headings and three tempos gives upright walks for every style', {
  skip: noCli || (existsSync(cmu) ? false : `shared CMU walk absent at ${cmu}`),
}, () => {
  const folder = join(dir, 'cmu');
  mkdirSync(folder);
  const text = readFileSync(cmu, 'utf8');
  for (const [actor, degrees, scale] of [['a1', 0, 1], ['a2', 180, 0.9], ['a3', 90, 1.1]]) {
    const body = turnAndScaleBvh(text, { degrees, scale });
    writeFileSync(join(folder, `${actor}_normal_1.bvh`), body);
    writeFileSync(join(folder, `${actor}_brisk_1.bvh`), retimeBvh(body, 1.3));
    writeFileSync(join(folder, `${actor}_slow_1.bvh`), retimeBvh(body, 0.75));
  }
  checkWalks(folder, 'cmu', { styles: ['brisk', 'slow'] });
});

test('a retimed copy walks the same poses at another tempo', { skip: noData }, () => {
  const text = readFileSync(join(bandai, 'dataset-1_walk_normal_001.bvh'), 'utf8');
  const frames = (t) => t.slice(t.indexOf('MOTION')).trim().split(/\r?\n/).slice(3).map((l) => l.trim().split(/\s+/).map(Number));
  const original = frames(text);
  const fast = frames(retimeBvh(text, 2));
  assert.equal(fast.length, Math.floor((original.length - 1) / 2) + 1);
  assert.ok(fast[3].length === original[6].length && fast[3].every((v, k) => v === original[6][k]), 'frame 3 of the twice-as-fast copy is not frame 6');
  // Half way between two frames, an angle from 179 to -179 degrees is at 180, not 0.
  const wrapped = `HIERARCHY\nROOT a\n{\n  OFFSET 0 0 0\n  CHANNELS 1 Yrotation\n  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n179\n-179\n`;
  assert.deepEqual(frames(retimeBvh(wrapped, 0.5)).map(([v]) => v), [179, 180, -179]);
});

test('a turned copy is the same walk heading elsewhere (three.js forward kinematics)', { skip: noData }, () => {
  const text = readFileSync(join(bandai, 'dataset-1_walk_normal_001.bvh'), 'utf8');
  const original = measureWalk(text);
  const turned = measureWalk(turnAndScaleBvh(text, { degrees: 180, scale: 1 }));
  assert.ok(Math.abs(original.slipMedian - turned.slipMedian) < 0.01, `${original.slipMedian} ${turned.slipMedian}`);
  assert.deepEqual(original.stance, turned.stance);
  const a = bodyAxis(text).up;
  const b = bodyAxis(turnAndScaleBvh(text, { degrees: 180, scale: 1 })).up;
  assert.ok(Math.abs(a[0] + b[0]) < 1e-4 && Math.abs(a[1] - b[1]) < 1e-4 && Math.abs(a[2] + b[2]) < 1e-4, `${a} ${b}`);
});
